#include "calibration/target_sweep_renderer.hpp"

#include <cmath>

#include "sim/sweep_renderer.hpp"

namespace focusdepth {

std::vector<TargetSweep> render_target_sweeps(const Scene& scene, std::size_t target_layer,
                                              const std::vector<double>& distances_m,
                                              const std::vector<double>& lens_power_dpt, const OpticsParams& optics,
                                              const FocusMeasureParams& focus, std::uint64_t seed) {
  std::vector<TargetSweep> out;
  auto measure = make_focus_measure(focus);
  for (double d : distances_m) {
    Scene s = scene;
    s.optics = optics;
    s.set_layer_distance(target_layer, d);
    const SweepRenderer renderer(s, TwoLensOptics(optics));
    TargetSweep sweep;
    sweep.target_distance_m = d;
    sweep.lens_power_dpt = lens_power_dpt;
    for (std::size_t k = 0; k < lens_power_dpt.size(); ++k) {
      cv::Mat fm;
      measure->compute(renderer.render_at_power(lens_power_dpt[k], seed + 1000 * out.size() + k), fm);
      sweep.focus_maps.push_back(fm);
    }
    const cv::Mat gt = renderer.ground_truth_depth();
    const cv::Size grid = sweep.focus_maps.front().size();
    sweep.target_mask = cv::Mat::zeros(grid, CV_8U);
    for (int y = 0; y < grid.height; ++y) {
      for (int x = 0; x < grid.width; ++x) {
        const float g = gt.at<float>(std::min(y * focus.stride, gt.rows - 1), std::min(x * focus.stride, gt.cols - 1));
        sweep.target_mask.at<std::uint8_t>(y, x) = std::abs(g - d) < 1e-4 ? 255 : 0;
      }
    }
    out.push_back(std::move(sweep));
  }
  return out;
}

}  // namespace focusdepth
