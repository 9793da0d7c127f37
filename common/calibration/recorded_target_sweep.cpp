#include "calibration/recorded_target_sweep.hpp"

#include <string>

#include "config/config_error.hpp"
#include "io/frame_io.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

TargetSweep load_target_sweep(const SweepManifest& manifest, double target_distance_m,
                              const OpticsParams& recording_optics, const FocusMeasureParams& focus,
                              const std::optional<cv::Rect>& target_roi) {
  if (!manifest.has_distances()) {
    throw InputError(manifest.path + ": no focus_distance_m on the frames: calibration needs each frame's lens power");
  }
  if (!(target_distance_m > 0)) {
    throw InputError(manifest.path + ": target distance " + std::to_string(target_distance_m) + " m is not positive");
  }
  const TwoLensOptics optics(recording_optics);
  auto measure = make_focus_measure(focus);
  TargetSweep sweep;
  sweep.target_distance_m = target_distance_m;
  FrameSizeCheck sizes;
  const std::vector<double> distances = manifest.distances_m();
  for (std::size_t i = 0; i < manifest.frames.size(); ++i) {
    const cv::Mat frame = load_frame_gray(manifest.frame_path(i));
    sizes.check(frame, manifest.path + ": " + manifest.frame_label(i));
    cv::Mat fm;
    measure->compute(frame, fm);
    sweep.focus_maps.push_back(fm);
    sweep.lens_power_dpt.push_back(optics.focal_power_dpt(distances[i]));
  }
  const cv::Size image = *sizes.size();
  const cv::Rect roi = target_roi.value_or(cv::Rect(0, 0, image.width, image.height));
  if (roi.area() <= 0 || (roi & cv::Rect(0, 0, image.width, image.height)) != roi) {
    throw InputError(manifest.path + ": target rectangle " + std::to_string(roi.x) + "," + std::to_string(roi.y) +
                     " " + std::to_string(roi.width) + "x" + std::to_string(roi.height) + " is empty or not inside the " +
                     size_text(image) + " frames");
  }
  const cv::Size grid = sweep.focus_maps.front().size();
  sweep.target_mask = cv::Mat::zeros(grid, CV_8U);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (roi.contains(cv::Point(x * focus.stride, y * focus.stride))) sweep.target_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  return sweep;
}

}  // namespace focusdepth
