// Calibration recovers the optics the frames were rendered with: β (so D2) and R/d, from checkerboard sweeps.
#include <gtest/gtest.h>

#include "calibration/optics_calibration.hpp"
#include "calibration/target_sweep_renderer.hpp"
#include "config/config_error.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

// The lens powers a calibration drives: the nominal optics' depth-of-field-stepped sweep 0.5–10 m (40 planes).
std::vector<double> nominal_powers() {
  std::vector<double> p;
  for (const auto& plane : FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(), 0.5, 10.0).planes)
    p.push_back(plane.power_dpt);
  return p;
}

OpticsParams true_optics() {
  OpticsParams t;  // differs from the nominal defaults by 0.5 mm in D2 (β by 0.15 dpt) and 9 % in R
  t.lens_separation_mm = 110.5;
  t.aperture_radius_mm = 2.9;
  return t;
}

std::vector<TargetSweep> render(const OpticsParams& truth) {
  const Scene scene = Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/checkerboard.yaml");
  return render_target_sweeps(scene, scene.layer_index("board"), {0.8, 1.5, 3.0}, nominal_powers(), truth,
                              FocusMeasureParams{}, 7);
}

const std::vector<TargetSweep>& sweeps() {
  static const std::vector<TargetSweep> s = render(true_optics());
  return s;
}

}  // namespace

TEST(OpticsCalibration, RecoversTheRenderedOpticsFromNominalStart) {
  const OpticsCalibration c = calibrate_optics(sweeps(), OpticsParams{});
  const TwoLensOptics truth(true_optics());
  std::printf("beta %.5f +- %.5f (true %.5f); D2 %.3f +- %.4f mm (true %.3f); gamma %.2f +- %.2f /dpt; "
              "rms %.4f; %zu cells, %zu residuals\n%s\n",
              c.beta_dpt, c.beta_stderr_dpt, truth.beta_dpt(), c.optics.lens_separation_mm,
              c.lens_separation_stderr_mm, true_optics().lens_separation_mm, c.blur_scale_per_dpt,
              c.blur_scale_stderr_per_dpt, c.rms_residual, c.cells, c.residuals, c.solver_report.c_str());
  // Stated tolerance: β within 0.01 dpt (a fifth of the 1 px depth of field), so D2 within 0.05 mm. The start is
  // 0.15 dpt (0.5 mm) off.
  EXPECT_NEAR(c.beta_dpt, truth.beta_dpt(), 0.01);
  EXPECT_NEAR(c.optics.lens_separation_mm, true_optics().lens_separation_mm, 0.05);
  // The reported uncertainty is finite and not absurdly optimistic or pessimistic against the actual error.
  EXPECT_GT(c.beta_stderr_dpt, 0.0);
  EXPECT_LT(c.beta_stderr_dpt, 0.01);
  EXPECT_EQ(c.sweep_rms.size(), 3u);
  EXPECT_LT(c.rms_residual, 0.1);
  // The untouched parameters are the initial ones.
  EXPECT_EQ(c.optics.focal_length_mm, OpticsParams{}.focal_length_mm);
  EXPECT_EQ(c.optics.blur_floor_px, OpticsParams{}.blur_floor_px);
  EXPECT_EQ(c.optics.aperture_radius_mm, OpticsParams{}.aperture_radius_mm);
}

TEST(OpticsCalibration, BlurScaleFollowsTheApertureRadius) {
  // γ = s/w ∝ R/d: the same board rendered with a 20 % larger aperture gives a 20 % larger γ (within 5 %), and the
  // same β. (With the normal kernel this fails: γ came out 2.6x larger, the kernel's shape error absorbed into γ.)
  OpticsParams wide = true_optics();
  wide.aperture_radius_mm = true_optics().aperture_radius_mm * 1.2;
  const OpticsCalibration a = calibrate_optics(sweeps(), OpticsParams{});
  const OpticsCalibration b = calibrate_optics(render(wide), OpticsParams{});
  std::printf("gamma %.2f -> %.2f (ratio %.3f, expected 1.2)\n", a.blur_scale_per_dpt, b.blur_scale_per_dpt,
              b.blur_scale_per_dpt / a.blur_scale_per_dpt);
  EXPECT_NEAR(b.blur_scale_per_dpt / a.blur_scale_per_dpt, 1.2, 0.06);
  EXPECT_NEAR(b.beta_dpt, a.beta_dpt, 0.01);
}

TEST(OpticsCalibration, BadSweepsAreInputErrorsNamingTheSweep) {
  std::vector<TargetSweep> s = sweeps();
  EXPECT_THROW(calibrate_optics({s[0]}, OpticsParams{}), InputError);  // one distance
  auto short_sweep = s;
  short_sweep[1].focus_maps.resize(4);
  short_sweep[1].lens_power_dpt.resize(4);
  try {
    calibrate_optics(short_sweep, OpticsParams{});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep 2"), std::string::npos) << e.what();
  }
  auto mismatch = s;
  mismatch[2].lens_power_dpt.pop_back();
  EXPECT_THROW(calibrate_optics(mismatch, OpticsParams{}), InputError);
  auto no_target = s;
  no_target[0].target_mask.setTo(0);
  EXPECT_THROW(calibrate_optics(no_target, OpticsParams{}), InputError);
}
