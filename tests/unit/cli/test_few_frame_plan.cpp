#include <gtest/gtest.h>

#include <cmath>

#include "focusdepth/sweep_plan_options.hpp"

namespace focusdepth {
namespace {

// The README's optics B: a smaller aperture and a shorter lens separation, so fewer 1 px depths of field in 0.5-10 m.
TwoLensOptics optics_b() {
  OpticsParams p;
  p.lens_separation_mm = 100;
  p.aperture_radius_mm = 2.5;
  p.blur_floor_px = 0.6;
  return TwoLensOptics(p);
}

TEST(FewFramePlan, IsTheSubsampledDepthOfFieldPlanWhenItHasEnoughPlanes) {
  const TwoLensOptics optics{OpticsParams{}};
  const FocalSweepPlan dof = FocalSweepPlan::depth_of_field_stepped(optics, kSweepNearM, kSweepFarM);
  for (int frames : {10, 40}) {
    ASSERT_GE(dof.size(), static_cast<std::size_t>(frames));
    EXPECT_EQ(few_frame_plan(optics, frames).distances_m(), dof.subsampled(frames).distances_m()) << frames;
  }
  // Optics B's 1 px plan has more than 10 planes: its 10-frame sweep is the sub-sampled one too.
  EXPECT_EQ(few_frame_plan(optics_b(), 10).distances_m(),
            FocalSweepPlan::depth_of_field_stepped(optics_b(), kSweepNearM, kSweepFarM).subsampled(10).distances_m());
}

TEST(FewFramePlan, HasAsManyPlanesAsAskedWhereTheOnePixelPlanHasFewer) {
  const TwoLensOptics b = optics_b();
  const std::size_t one_px = FocalSweepPlan::depth_of_field_stepped(b, kSweepNearM, kSweepFarM).size();
  ASSERT_LT(one_px, 40u);  // 22: the 40-frame sweep was 22 frames on these optics
  const FocalSweepPlan plan = few_frame_plan(b, 40);
  ASSERT_EQ(plan.size(), 40u);
  const auto d = plan.distances_m();
  EXPECT_DOUBLE_EQ(d.front(), kSweepNearM);
  EXPECT_DOUBLE_EQ(d.back(), kSweepFarM);
  // Equal steps in diopters, as a depth-of-field-stepped plan's are.
  const double step = 1.0 / d[0] - 1.0 / d[1];
  for (std::size_t k = 1; k < d.size(); ++k) EXPECT_NEAR(1.0 / d[k - 1] - 1.0 / d[k], step, 1e-9) << k;
}

}  // namespace
}  // namespace focusdepth
