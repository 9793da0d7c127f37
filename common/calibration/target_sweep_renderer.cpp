#include "calibration/target_sweep_renderer.hpp"

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "sim/sweep_renderer.hpp"

namespace focusdepth {
namespace {

SweepRenderer target_renderer(const Scene& scene, std::size_t target_layer, double distance_m,
                              const OpticsParams& optics) {
  Scene s = scene;
  s.optics = optics;
  s.breathing = optics.breathing;
  s.set_layer_distance(target_layer, distance_m);
  return SweepRenderer(s, TwoLensOptics(optics));
}

}  // namespace

std::vector<TargetSweep> render_target_sweeps(const Scene& scene, std::size_t target_layer,
                                              const std::vector<double>& distances_m,
                                              const std::vector<double>& lens_power_dpt, const OpticsParams& optics,
                                              const FocusMeasureParams& focus, std::uint64_t seed) {
  return render_target_sweeps(scene, target_layer, distances_m, lens_power_dpt, optics,
                              std::vector<FocusMeasureParams>{focus}, seed)
      .front();
}

std::vector<std::vector<TargetSweep>> render_target_sweeps(
    const Scene& scene, std::size_t target_layer, const std::vector<double>& distances_m,
    const std::vector<double>& lens_power_dpt, const OpticsParams& optics, const std::vector<FocusMeasureParams>& focus,
    std::uint64_t seed, const std::optional<BreathingLaw>& correction) {
  std::vector<std::vector<TargetSweep>> out(focus.size());
  std::vector<std::unique_ptr<FocusMeasure>> measures;
  for (const auto& f : focus) measures.push_back(make_focus_measure(f));
  for (std::size_t j = 0; j < distances_m.size(); ++j) {
    const double d = distances_m[j];
    const SweepRenderer renderer = target_renderer(scene, target_layer, d, optics);
    std::vector<TargetSweep> sweeps(focus.size());
    for (std::size_t k = 0; k < lens_power_dpt.size(); ++k) {
      cv::Mat frame = renderer.render_at_power(lens_power_dpt[k], seed + 1000 * j + k);
      if (correction) frame = correction->to_focus_geometry(frame, d, lens_power_dpt[k]);
      for (std::size_t m = 0; m < focus.size(); ++m) {
        cv::Mat fm;
        measures[m]->compute(frame, fm);
        sweeps[m].focus_maps.push_back(fm);
      }
    }
    const cv::Mat gt = renderer.ground_truth_depth();
    for (std::size_t m = 0; m < focus.size(); ++m) {
      TargetSweep& sweep = sweeps[m];
      sweep.target_distance_m = d;
      sweep.lens_power_dpt = lens_power_dpt;
      const cv::Size grid = sweep.focus_maps.front().size();
      const int stride = focus[m].stride;
      sweep.target_mask = cv::Mat::zeros(grid, CV_8U);
      for (int y = 0; y < grid.height; ++y) {
        for (int x = 0; x < grid.width; ++x) {
          const float g = gt.at<float>(std::min(y * stride, gt.rows - 1), std::min(x * stride, gt.cols - 1));
          sweep.target_mask.at<std::uint8_t>(y, x) = std::abs(g - d) < 1e-4 ? 255 : 0;
        }
      }
      out[m].push_back(std::move(sweep));
    }
  }
  return out;
}

std::vector<BreathingFrame> register_rendered_target(const Scene& scene, std::size_t target_layer, double distance_m,
                                                     const std::vector<double>& lens_power_dpt,
                                                     const OpticsParams& optics, std::uint64_t seed,
                                                     std::size_t sweep) {
  const SweepRenderer renderer = target_renderer(scene, target_layer, distance_m, optics);
  std::vector<cv::Mat> frames;
  for (std::size_t k = 0; k < lens_power_dpt.size(); ++k)
    frames.push_back(renderer.render_at_power(lens_power_dpt[k], seed + 1000 * sweep + k));
  // The target in focus, a few pixels inside its outline: the wall behind it breathes at another scale.
  const cv::Mat gt = renderer.ground_truth_depth();
  cv::Mat mask = cv::abs(gt - distance_m) < 1e-4, inner;
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return register_target_frames(frames, lens_power_dpt, distance_m, inner, sweep);
}

}  // namespace focusdepth
