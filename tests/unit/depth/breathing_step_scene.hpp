#pragma once
// A synthetic breathing sweep for the breathing tests (depth and depth_fit): a near surface (1 m) on the left of a
// vertical edge 30 cells right of the optical centre, a far one (4 m) right of it, in the FIRST plane's geometry. Each
// plane's focus measure is a Gaussian in diopters around the visible surface's distance, and the surfaces are drawn at
// the true chief-ray scale of their own distance (the near one in front, so the edge moves with the near surface's
// scale m(1 m, P_k) / m(1 m, P_1)). Stride 1, so grid cells are pixels.
#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "optics/focal_sweep_plan.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth::test {

struct BreathingStepScene {
  OpticsParams optics;
  std::vector<double> planes_m;
  cv::Size grid{96, 6};
  double near_m = 1.0, far_m = 4.0;
  double edge_offset = 30.0;  // cells right of the centre, first plane's geometry
  double width_dpt = 0.15;

  BreathingStepScene() {
    optics.lens_separation_mm = 100.0;  // the README's optics B: +18 % image scale over a 0.5–10 m sweep at 4 m
    optics.aperture_radius_mm = 2.5;
    optics.blur_floor_px = 0.6;
    optics.breathing = true;
    planes_m = FocalSweepPlan::uniform_diopters(TwoLensOptics(optics), 0.5, 10.0, 30).distances_m();
  }
  double center_x() const { return (grid.width - 1) / 2.0; }
  // The edge in the first plane's geometry: cells with x below it see the near surface.
  double edge_x() const { return center_x() + edge_offset; }
  double truth_m(int x) const { return x < edge_x() ? near_m : far_m; }

  cv::Mat measure(int plane) const {
    const TwoLensOptics lens(optics);
    const double plane_m = planes_m[static_cast<std::size_t>(plane - 1)];
    const double p_k = lens.focal_power_dpt(plane_m), p_1 = lens.focal_power_dpt(planes_m.front());
    const double near_scale = lens.magnification_at_power(near_m, p_k) / lens.magnification_at_power(near_m, p_1);
    const double edge_in_frame = center_x() + edge_offset * near_scale;
    const auto curve = [&](double surface_m) {
      const double d = 1.0 / plane_m - 1.0 / surface_m;
      return static_cast<float>(std::exp(-d * d / (2 * width_dpt * width_dpt)));
    };
    cv::Mat fm(grid, CV_32F);
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < grid.width; ++x) fm.at<float>(y, x) = curve(x < edge_in_frame ? near_m : far_m);
    return fm;
  }

  // Cells (off the edge's own column) whose depth is more than 10 % from the truth in the first plane's geometry.
  int wrong_cells(const cv::Mat& depth) const {
    int wrong = 0;
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x) {
        if (std::abs(x - edge_x()) < 1.0) continue;
        const float d = depth.at<float>(y, x);
        if (!std::isfinite(d) || std::abs(d - truth_m(x)) > 0.1 * truth_m(x)) ++wrong;
      }
    return wrong;
  }
};

}  // namespace focusdepth::test
