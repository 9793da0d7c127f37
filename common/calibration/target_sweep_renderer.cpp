#include "calibration/target_sweep_renderer.hpp"

#include <cmath>
#include <memory>

#include "sim/sweep_renderer.hpp"

namespace focusdepth {

std::vector<TargetSweep> render_target_sweeps(const Scene& scene, std::size_t target_layer,
                                              const std::vector<double>& distances_m,
                                              const std::vector<double>& lens_power_dpt, const OpticsParams& optics,
                                              const FocusMeasureParams& focus, std::uint64_t seed) {
  return render_target_sweeps(scene, target_layer, distances_m, lens_power_dpt, optics,
                              std::vector<FocusMeasureParams>{focus}, seed)
      .front();
}

std::vector<std::vector<TargetSweep>> render_target_sweeps(const Scene& scene, std::size_t target_layer,
                                                           const std::vector<double>& distances_m,
                                                           const std::vector<double>& lens_power_dpt,
                                                           const OpticsParams& optics,
                                                           const std::vector<FocusMeasureParams>& focus,
                                                           std::uint64_t seed) {
  std::vector<std::vector<TargetSweep>> out(focus.size());
  std::vector<std::unique_ptr<FocusMeasure>> measures;
  for (const auto& f : focus) measures.push_back(make_focus_measure(f));
  for (std::size_t j = 0; j < distances_m.size(); ++j) {
    const double d = distances_m[j];
    Scene s = scene;
    s.optics = optics;
    s.set_layer_distance(target_layer, d);
    const SweepRenderer renderer(s, TwoLensOptics(optics));
    std::vector<TargetSweep> sweeps(focus.size());
    for (std::size_t k = 0; k < lens_power_dpt.size(); ++k) {
      const cv::Mat frame = renderer.render_at_power(lens_power_dpt[k], seed + 1000 * j + k);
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

}  // namespace focusdepth
