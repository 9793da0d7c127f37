// Focus breathing of target sweeps: the law is measured from the target's image scale (optical centre, stop
// distance), and the correction brings a breathing target back to its in-focus geometry.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <fstream>

#include "calibration/calibration_file.hpp"
#include "calibration/target_breathing.hpp"
#include "calibration/target_sweep_renderer.hpp"
#include "config/config_error.hpp"
#include "depth/focus_breathing.hpp"
#include "optics/two_lens_optics.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

// The second optics, breathing, with the axis 30 px left of and 15 px below the image centre.
OpticsParams breathing_optics() {
  OpticsParams o;
  o.lens_separation_mm = 100;
  o.aperture_radius_mm = 2.5;
  o.blur_floor_px = 0.6;
  o.breathing = true;
  o.optical_center_px = std::array<double, 2>{289.5, 254.5};
  return o;
}

Scene checkerboard() { return Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/checkerboard.yaml"); }

// Powers around the target's focus, 0.5 px of blur apart, up to 5 px each side.
std::vector<double> powers_near(const TwoLensOptics& optics, double distance_m) {
  const double focus = optics.focal_power_dpt(distance_m);
  const double step = 0.5 / (optics.blur_radius_px_at_power(distance_m, focus + 0.1) / 0.1);
  std::vector<double> p;
  for (int k = -10; k <= 10; ++k) p.push_back(focus + k * step);
  return p;
}

}  // namespace

TEST(TargetBreathing, FitRecoversAnExactLaw) {
  const double stop = 0.1;
  const cv::Point2d c(300, 250);
  std::vector<BreathingFrame> frames;
  for (double o : {1.0, 2.0}) {
    for (int k = -4; k <= 4; ++k) {
      if (k == 0) continue;
      BreathingFrame f;
      f.object_m = o;
      f.reference_power_dpt = 20.0 + 1 / o;
      f.power_dpt = f.reference_power_dpt + 0.05 * k;
      f.scale = chief_ray_scale(stop, o, f.power_dpt, f.reference_power_dpt);
      f.shift_px = (1 - f.scale) * c;
      frames.push_back(f);
    }
  }
  const BreathingMeasurement m = fit_breathing(frames);
  EXPECT_NEAR(m.stop_m, stop, 1e-9);
  EXPECT_NEAR(m.center_px.x, c.x, 1e-6);
  EXPECT_NEAR(m.center_px.y, c.y, 1e-6);
  EXPECT_LT(m.scale_rms, 1e-12);
  EXPECT_EQ(m.frames, frames.size());
}

TEST(TargetBreathing, TargetsThatDoNotBreatheAreAnError) {
  std::vector<BreathingFrame> frames(8);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].object_m = 2;
    frames[k].power_dpt = 20 + 0.05 * static_cast<double>(k);
    frames[k].reference_power_dpt = 20;
    frames[k].scale = 1 + 1e-4 * static_cast<double>(k % 2);
  }
  EXPECT_THROW(fit_breathing(frames), InputError);
  EXPECT_THROW(fit_breathing({}), InputError);
}

TEST(TargetBreathing, ChiefRayScaleIsTheOpticsMagnificationRatio) {
  const TwoLensOptics optics(breathing_optics());
  for (double o : {0.8, 2.0, 6.0}) {
    const double p = optics.focal_power_dpt(o) + 0.3, ref = optics.focal_power_dpt(o);
    EXPECT_NEAR(chief_ray_scale(0.1, o, p, ref), optics.magnification_at_power(o, p) / optics.magnification(o), 1e-12);
  }
}

// Stated tolerances: the centre within 3 px, the stop distance within 2 % (the target's image scale changes by
// ≈ 1.5 % over the registered frames, so 2 % of the stop is 0.03 % of scale: a tenth of a pixel at the board's edge).
TEST(TargetBreathing, RecoversTheRenderedOffCentreAxisAndStop) {
  const Scene scene = checkerboard();
  const OpticsParams truth = breathing_optics();
  const TwoLensOptics optics(truth);
  std::vector<BreathingFrame> frames;
  const std::vector<double> distances{1.0, 2.0};
  for (std::size_t j = 0; j < distances.size(); ++j) {
    auto f = register_rendered_target(scene, scene.layer_index("board"), distances[j],
                                      powers_near(optics, distances[j]), truth, 3, j);
    frames.insert(frames.end(), f.begin(), f.end());
  }
  const BreathingMeasurement m = fit_breathing(frames);
  std::printf("stop %.2f +- %.2f mm, centre %.2f,%.2f +- %.2f,%.2f px, %zu frames, span %.4f, rms %.6f\n",
              m.stop_m * 1e3, m.stop_stderr_m * 1e3, m.center_px.x, m.center_px.y, m.center_stderr_px.x,
              m.center_stderr_px.y, m.frames, m.scale_span, m.scale_rms);
  EXPECT_GE(m.frames, 20u);
  EXPECT_NEAR(m.stop_m, 0.1, 0.002);
  EXPECT_NEAR(m.center_px.x, 289.5, 3.0);
  EXPECT_NEAR(m.center_px.y, 254.5, 3.0);
  EXPECT_LT(m.stop_stderr_m, 0.002);
}

// The correction undoes the rendered breathing: a defocused breathing frame corrected to the in-focus geometry
// registers to the in-focus frame at scale 1 (uncorrected: the law's scale, which the test first checks is large).
TEST(TargetBreathing, CorrectionBringsTheTargetToItsInFocusGeometry) {
  const Scene scene = checkerboard();
  const OpticsParams truth = breathing_optics();
  const TwoLensOptics optics(truth);
  const double d = 1.5, focus = optics.focal_power_dpt(d);
  const std::vector<double> powers{focus, focus + 0.06};
  const BreathingLaw law = BreathingLaw::from_optics(truth, scene.image_size);
  EXPECT_NEAR(law.scale(d, focus), 1.0, 1e-12);
  EXPECT_GT(std::abs(law.scale(d, powers[1]) - 1.0), 4e-3);
  // Register the rendered frames with and without the correction.
  Scene s = scene;
  s.optics = truth;
  s.breathing = true;
  s.set_layer_distance(s.layer_index("board"), d);
  const SweepRenderer renderer(s, optics);
  const cv::Mat sharp = renderer.render_at_power(focus, 1), blurred = renderer.render_at_power(powers[1], 2);
  cv::Mat mask = cv::abs(renderer.ground_truth_depth() - d) < 1e-4;
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
  const auto raw = register_target_frames({sharp, blurred}, powers, d, mask, 0);
  const auto corrected =
      register_target_frames({sharp, law.to_focus_geometry(blurred, d, powers[1])}, powers, d, mask, 0);
  ASSERT_EQ(raw.size(), 1u);
  ASSERT_EQ(corrected.size(), 1u);
  EXPECT_NEAR(raw.front().scale, law.scale(d, powers[1]), 3e-4);
  EXPECT_NEAR(corrected.front().scale, 1.0, 3e-4);
  EXPECT_NEAR(corrected.front().shift_px.x, 0.0, 0.1);
  EXPECT_NEAR(corrected.front().shift_px.y, 0.0, 0.1);
}

// What calibrate writes of a measured law reaches the depth pipeline through the file: the optics' breathing, optical
// centre and stop distance survive the file and CalibrationFile::optics_for a breathing recording without a centre.
TEST(TargetBreathing, TheMeasuredLawRoundTripsThroughTheCalibrationFile) {
  OpticsParams measured = breathing_optics();
  measured.stop_distance_mm = 99.2;
  const std::string path = ::testing::TempDir() + "fd_breathing_calibration.yaml";
  { std::ofstream(path) << calibration_yaml(measured, {}); }
  const CalibrationFile file = CalibrationFile::load(path);
  OpticsParams recording = breathing_optics();
  recording.optical_center_px.reset();
  const OpticsParams used = file.optics_for(recording, "the recording");
  EXPECT_TRUE(used.breathing);
  ASSERT_TRUE(used.optical_center_px);
  EXPECT_DOUBLE_EQ((*used.optical_center_px)[0], 289.5);
  EXPECT_DOUBLE_EQ((*used.optical_center_px)[1], 254.5);
  ASSERT_TRUE(used.stop_distance_mm);
  EXPECT_DOUBLE_EQ(*used.stop_distance_mm, 99.2);
  EXPECT_NEAR(breathing_stop_m(used), 0.0992, 1e-12);
}
