// Focus breathing correction (focus_breathing.hpp): the scale law, the resample back to the first plane's geometry,
// and the depth estimator's use of it for every method.
#include <gtest/gtest.h>

#include <cmath>

#include "breathing_step_scene.hpp"
#include "config/yaml_section.hpp"
#include "depth/depth_estimator.hpp"
#include "depth/focus_breathing.hpp"

using namespace focusdepth;

namespace {

const test::BreathingStepScene kScene;

// The chief ray's image height per object height, written out from the formula D1·h / |D2 + o − o·D2·P2|.
double chief_ray(const OpticsParams& p, double o, double power) {
  const double d1 = p.sensor_distance_mm * 1e-3, d2 = p.lens_separation_mm * 1e-3;
  return d1 / std::abs(d2 + o - o * d2 * power);
}

}  // namespace

TEST(FocusBreathing, ScaleIsExactlyOneAtTheFirstPlanesPower) {
  const FocusBreathingCorrection c(kScene.optics, kScene.planes_m, kScene.grid, 1);
  ASSERT_TRUE(c.active());
  EXPECT_EQ(c.scale(1), 1.0);  // exactly: plane 1 is the reference and is not resampled
  EXPECT_EQ(breathing_scale(TwoLensOptics(kScene.optics), 2.0, 2.0), 1.0);
}

TEST(FocusBreathing, ScaleFollowsTheChiefRayAtTheFramesOwnPlane) {
  const TwoLensOptics lens(kScene.optics);
  const FocusBreathingCorrection c(kScene.optics, kScene.planes_m, kScene.grid, 1);
  const double p1 = lens.focal_power_dpt(kScene.planes_m.front());
  for (int k = 2; k <= static_cast<int>(kScene.planes_m.size()); ++k) {
    const double i = kScene.planes_m[static_cast<std::size_t>(k - 1)];
    const double expected = chief_ray(kScene.optics, i, lens.focal_power_dpt(i)) / chief_ray(kScene.optics, i, p1);
    EXPECT_NEAR(c.scale(k), expected, 1e-12) << "plane " << k;
  }
  // Optics B over 0.5–10 m: the far end's image is ~18 % larger than the first (near) plane's.
  EXPECT_NEAR(c.scale(static_cast<int>(kScene.planes_m.size())), 1.18, 0.01);
}

TEST(FocusBreathing, AMeasuredStopDistanceSetsTheLaw) {
  // stop_distance_mm (calibrate --measure-breathing) replaces D2 in the chief ray; equal to D2 it changes nothing.
  const TwoLensOptics lens(kScene.optics);
  OpticsParams same = kScene.optics, nearer = kScene.optics;
  same.stop_distance_mm = kScene.optics.lens_separation_mm;
  nearer.stop_distance_mm = 0.8 * kScene.optics.lens_separation_mm;
  const FocusBreathingCorrection reference(kScene.optics, kScene.planes_m, kScene.grid, 1),
      with_same(same, kScene.planes_m, kScene.grid, 1), with_nearer(nearer, kScene.planes_m, kScene.grid, 1);
  const double p1 = lens.focal_power_dpt(kScene.planes_m.front());
  const double stop = 0.8 * kScene.optics.lens_separation_mm * 1e-3;
  for (int k = 2; k <= static_cast<int>(kScene.planes_m.size()); ++k) {
    const double i = kScene.planes_m[static_cast<std::size_t>(k - 1)];
    EXPECT_NEAR(with_same.scale(k), reference.scale(k), 1e-12) << "plane " << k;
    const double expected =
        std::abs(i * (1 - stop * p1) + stop) / std::abs(i * (1 - stop * lens.focal_power_dpt(i)) + stop);
    EXPECT_NEAR(with_nearer.scale(k), expected, 1e-12) << "plane " << k;
  }
  const int last = static_cast<int>(kScene.planes_m.size());
  EXPECT_GT(std::abs(with_nearer.scale(last) - reference.scale(last)), 0.02);  // the law did change
}

TEST(FocusBreathing, ScaledMeasureComesBackToTheFirstPlanesGeometry) {
  // A smooth measure defined in the first plane's geometry, drawn in plane k's at the law's scale about the centre.
  const cv::Size grid(160, 120);
  const int stride = 4;
  const FocusBreathingCorrection c(kScene.optics, kScene.planes_m, grid, stride, cv::Size(640, 480));
  const cv::Point2d center(79.5, 59.5);  // the image centre (319.5, 239.5) on the stride-4 grid: (p − 1.5) / 4
  const auto first = [](double x, double y) { return 1.0 + 0.5 * std::sin(x / 7.0) * std::cos(y / 5.0); };
  const int k = static_cast<int>(kScene.planes_m.size());
  const double g = c.scale(k);
  cv::Mat fm(grid, CV_32F);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      fm.at<float>(y, x) = static_cast<float>(first(center.x + (x - center.x) / g, center.y + (y - center.y) / g));
  FocusBreathingCorrection correction = c;
  const cv::Mat back = correction.measure(k, fm).clone();
  double worst = 0, uncorrected = 0;
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      // Only where plane k's frame saw the point (the rest is the border, replicated).
      const double sx = center.x + g * (x - center.x), sy = center.y + g * (y - center.y);
      if (sx < 0 || sy < 0 || sx > grid.width - 1 || sy > grid.height - 1) continue;
      worst = std::max(worst, std::abs(back.at<float>(y, x) - first(x, y)));
      uncorrected = std::max(uncorrected, std::abs(fm.at<float>(y, x) - first(x, y)));
    }
  EXPECT_LT(worst, 0.02);       // bilinear on a pattern of ~40-cell period
  EXPECT_GT(uncorrected, 0.5);  // the scale moved it by up to ~14 cells
}

TEST(FocusBreathing, OpticalCentreFromTheOpticsBlockStaysPut) {
  YamlSection s = YamlSection::from_string("{lens_separation_mm: 100, breathing: on, optical_center_px: [300, 200]}");
  const OpticsParams optics = OpticsParams::from_yaml(s);
  ASSERT_TRUE(optics.breathing);
  FocusBreathingCorrection c(optics, kScene.planes_m, cv::Size(160, 120), 4, cv::Size(640, 480));
  EXPECT_EQ(c.optical_center_px(), cv::Point2d(300, 200));
  // A single bright cell at the centre's (pixel 300,200 is at 74.6,49.6 on the stride-4 grid)…
  cv::Mat fm = cv::Mat::zeros(120, 160, CV_32F);
  fm.at<float>(50, 75) = 1.0f;
  const cv::Mat back = c.measure(30, fm);
  // …stays within a cell of it while the image around it grows 18 %.
  cv::Point peak;
  cv::minMaxLoc(back, nullptr, nullptr, nullptr, &peak);
  EXPECT_LE(std::abs(peak.x - 75), 1);
  EXPECT_LE(std::abs(peak.y - 50), 1);
}

TEST(FocusBreathing, InactiveWithoutBreathingOrDistances) {
  OpticsParams off = kScene.optics;
  off.breathing = false;
  const cv::Mat fm = kScene.measure(30);
  FocusBreathingCorrection no_breathing(off, kScene.planes_m, kScene.grid, 1);
  FocusBreathingCorrection no_distances(kScene.optics, {}, kScene.grid, 1);
  FocusBreathingCorrection no_optics(std::nullopt, kScene.planes_m, kScene.grid, 1);
  for (FocusBreathingCorrection* c : {&no_breathing, &no_distances, &no_optics}) {
    EXPECT_FALSE(c->active());
    EXPECT_EQ(c->scale(30), 1.0);
    EXPECT_EQ(c->measure(30, fm).data, fm.data);  // the map itself, untouched
  }
}

TEST(FocusBreathing, OpticsBlockReadsAndWritesTheSwitch) {
  YamlSection s = YamlSection::from_string("{breathing: on, optical_center_px: [320.5, 240]}");
  const OpticsParams p = OpticsParams::from_yaml(s);
  YAML::Emitter out;
  p.write_yaml(out);
  YamlSection back = YamlSection::from_string(out.c_str());
  EXPECT_EQ(OpticsParams::from_yaml(back), p);
  YamlSection defaults = YamlSection::from_string("{}");
  EXPECT_FALSE(OpticsParams::from_yaml(defaults).breathing);
  YamlSection bad = YamlSection::from_string("{optical_center_px: [1, 2, 3]}");
  EXPECT_THROW(OpticsParams::from_yaml(bad), ConfigError);
  YamlSection word = YamlSection::from_string("{breathing: sometimes}");
  EXPECT_THROW(OpticsParams::from_yaml(word), ConfigError);
}

// Every method's depth comes out in the first plane's geometry: the cells the near surface's breathing sweeps over
// are the far surface's there, and are found so only with the correction.
TEST(FocusBreathing, EveryMethodsDepthIsInTheFirstPlanesGeometry) {
  OpticsParams off = kScene.optics;
  off.breathing = false;
  const int n = static_cast<int>(kScene.planes_m.size());
  for (DepthMethod method : {DepthMethod::heisenberg, DepthMethod::model, DepthMethod::gauss}) {
    const auto depth = [&](const OpticsParams& optics) {
      FocusCurveFitOptions model;
      model.kernel = FocusCurveKernel::normal;
      DepthEstimator e(method, kScene.grid, n, kScene.planes_m, optics, model, true, false);
      for (int k = 1; k <= n; ++k) e.add(k, kScene.measure(k));
      return e.finish(DepthThreshold{}).depth;
    };
    const std::string name = depth_method_name(method);
    EXPECT_EQ(kScene.wrong_cells(depth(kScene.optics)), 0) << name;
    EXPECT_GT(kScene.wrong_cells(depth(off)), 0) << name << ": the scene must show the breathing";
  }
}
