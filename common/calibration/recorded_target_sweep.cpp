#include "calibration/recorded_target_sweep.hpp"

#include <algorithm>
#include <string>

#include "config/config_error.hpp"
#include "io/frame_io.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

namespace {

void check_recorded(const SweepManifest& manifest, double target_distance_m) {
  if (!manifest.has_distances()) {
    throw InputError(manifest.path + ": no focus_distance_m on the frames: calibration needs each frame's lens power");
  }
  if (!(target_distance_m > 0)) {
    throw InputError(manifest.path + ": target distance " + std::to_string(target_distance_m) + " m is not positive");
  }
}

// Each frame (checked to be one size) with its lens power, recovered through the recording's optics.
template <typename Fn>
cv::Size for_each_frame(const SweepManifest& manifest, const OpticsParams& recording_optics, Fn&& fn) {
  const TwoLensOptics optics(recording_optics);
  FrameSizeCheck sizes;
  const std::vector<double> distances = manifest.distances_m();
  for (std::size_t i = 0; i < manifest.frames.size(); ++i) {
    const cv::Mat frame = load_frame_gray(manifest.frame_path(i));
    sizes.check(frame, manifest.path + ": " + manifest.frame_label(i));
    fn(frame, optics.focal_power_dpt(distances[i]));
  }
  return *sizes.size();
}

cv::Rect target_rect(const SweepManifest& manifest, cv::Size image, const std::optional<cv::Rect>& target_roi) {
  const cv::Rect roi = target_roi.value_or(cv::Rect(0, 0, image.width, image.height));
  if (roi.area() <= 0 || (roi & cv::Rect(0, 0, image.width, image.height)) != roi) {
    throw InputError(manifest.path + ": target rectangle " + std::to_string(roi.x) + "," + std::to_string(roi.y) +
                     " " + std::to_string(roi.width) + "x" + std::to_string(roi.height) + " is empty or not inside the " +
                     size_text(image) + " frames");
  }
  return roi;
}

}  // namespace

TargetSweep load_target_sweep(const SweepManifest& manifest, double target_distance_m,
                              const OpticsParams& recording_optics, const FocusMeasureParams& focus,
                              const std::optional<cv::Rect>& target_roi,
                              const std::optional<BreathingLaw>& correction) {
  check_recorded(manifest, target_distance_m);
  auto measure = make_focus_measure(focus);
  TargetSweep sweep;
  sweep.target_distance_m = target_distance_m;
  const cv::Size image = for_each_frame(manifest, recording_optics, [&](const cv::Mat& frame, double power) {
    cv::Mat fm;
    measure->compute(correction ? correction->to_focus_geometry(frame, target_distance_m, power) : frame, fm);
    sweep.focus_maps.push_back(fm);
    sweep.lens_power_dpt.push_back(power);
  });
  const cv::Rect roi = target_rect(manifest, image, target_roi);
  const cv::Size grid = sweep.focus_maps.front().size();
  sweep.target_mask = cv::Mat::zeros(grid, CV_8U);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (roi.contains(cv::Point(x * focus.stride, y * focus.stride))) sweep.target_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  return sweep;
}

std::vector<BreathingFrame> register_recorded_target(const SweepManifest& manifest, double target_distance_m,
                                                     const OpticsParams& recording_optics,
                                                     const std::optional<cv::Rect>& target_roi, std::size_t sweep) {
  check_recorded(manifest, target_distance_m);
  std::vector<cv::Mat> frames;
  std::vector<double> powers;
  const TwoLensOptics optics(recording_optics);
  const cv::Size image = for_each_frame(manifest, recording_optics, [&](const cv::Mat& frame, double power) {
    if (optics.blur_radius_px_at_power(target_distance_m, power) > kBreathingRegisterBlurPx) return;
    frames.push_back(frame);
    powers.push_back(power);
  });
  const cv::Rect roi = target_rect(manifest, image, target_roi);
  cv::Mat mask = cv::Mat::zeros(image, CV_8U);
  const int inset = std::min({4, roi.width / 4, roi.height / 4});
  mask(cv::Rect(roi.x + inset, roi.y + inset, roi.width - 2 * inset, roi.height - 2 * inset)).setTo(255);
  return register_target_frames(frames, powers, target_distance_m, mask, sweep);
}

}  // namespace focusdepth
