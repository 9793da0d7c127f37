#include <gtest/gtest.h>

#include <cmath>

#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

void expect_well_formed(const FocalSweepPlan& plan, const TwoLensOptics& optics) {
  ASSERT_FALSE(plan.planes.empty());
  for (std::size_t k = 0; k < plan.planes.size(); ++k) {
    EXPECT_EQ(plan.planes[k].index, static_cast<int>(k + 1));
    EXPECT_NEAR(plan.planes[k].power_dpt, optics.focal_power_dpt(plan.planes[k].distance_m), 1e-12);
    if (k > 0) {
      EXPECT_GT(plan.planes[k].distance_m, plan.planes[k - 1].distance_m);  // near → far
      EXPECT_LT(plan.planes[k].power_dpt, plan.planes[k - 1].power_dpt);
    }
  }
}

}  // namespace

TEST(FocalSweepPlan, UniformDistanceIsTheThesisFiveCentimetreSweep) {
  const TwoLensOptics optics;
  const auto plan = FocalSweepPlan::uniform_distance(optics, 0.5, 10.0, 0.05);
  ASSERT_EQ(plan.size(), 191u);  // (10 − 0.5)/0.05 + 1
  expect_well_formed(plan, optics);
  EXPECT_DOUBLE_EQ(plan.planes.front().distance_m, 0.5);
  EXPECT_NEAR(plan.planes.back().distance_m, 10.0, 1e-9);
  EXPECT_NEAR(plan.planes[20].distance_m, 1.5, 1e-12);
  // A step that does not divide the range stops at the last step not beyond far.
  const auto uneven = FocalSweepPlan::uniform_distance(optics, 1.0, 2.0, 0.3);
  ASSERT_EQ(uneven.size(), 4u);
  EXPECT_NEAR(uneven.planes.back().distance_m, 1.9, 1e-12);
}

TEST(FocalSweepPlan, UniformDioptersIsEvenIn1OverDistance) {
  const TwoLensOptics optics;
  const auto plan = FocalSweepPlan::uniform_diopters(optics, 0.5, 10.0, 20);
  ASSERT_EQ(plan.size(), 20u);
  expect_well_formed(plan, optics);
  EXPECT_DOUBLE_EQ(plan.planes.front().distance_m, 0.5);
  EXPECT_DOUBLE_EQ(plan.planes.back().distance_m, 10.0);
  const double step = 1.9 / 19.0;
  for (std::size_t k = 1; k < plan.size(); ++k)
    EXPECT_NEAR(plan.planes[k - 1].power_dpt - plan.planes[k].power_dpt, step, 1e-12);
  EXPECT_THROW(FocalSweepPlan::uniform_diopters(optics, 0.5, 10.0, 1), std::invalid_argument);
}

TEST(FocalSweepPlan, DepthOfFieldSteppedTilesTheRange) {
  const TwoLensOptics optics;
  const auto plan = FocalSweepPlan::depth_of_field_stepped(optics, 0.5, 10.0, 1.0);
  // About 40 planes, as the thesis's variable-interval sweep (the assumed R = 3.2 mm is chosen for this).
  EXPECT_GE(plan.size(), 36u);
  EXPECT_LE(plan.size(), 44u);
  expect_well_formed(plan, optics);
  EXPECT_DOUBLE_EQ(plan.planes.front().distance_m, 0.5);
  EXPECT_DOUBLE_EQ(plan.planes.back().distance_m, 10.0);
  // Fig. 3-26: each plane's near depth-of-field edge is the previous plane's far edge (all but the shorter last step).
  for (std::size_t k = 1; k + 1 < plan.size(); ++k) {
    const double prev_far = optics.depth_of_field(plan.planes[k - 1].distance_m).far_m;
    const double near = optics.depth_of_field(plan.planes[k].distance_m).near_m;
    EXPECT_NEAR(near, prev_far, 1e-9 * prev_far * prev_far) << k;
  }
  // The last plane's near edge overlaps the previous far edge: no gap in coverage.
  const std::size_t n = plan.size();
  EXPECT_LE(optics.depth_of_field(plan.planes[n - 1].distance_m).near_m,
            optics.depth_of_field(plan.planes[n - 2].distance_m).far_m + 1e-9);
  // A looser threshold needs fewer planes.
  EXPECT_LT(FocalSweepPlan::depth_of_field_stepped(optics, 0.5, 10.0, 2.0).size(), plan.size());
}

TEST(FocalSweepPlan, SubsamplingKeepsEndsAndReindexes) {
  const TwoLensOptics optics;
  const auto full = FocalSweepPlan::uniform_distance(optics, 0.5, 10.0, 0.05);
  const auto sub = full.subsampled(10);
  ASSERT_EQ(sub.size(), 10u);
  expect_well_formed(sub, optics);
  EXPECT_DOUBLE_EQ(sub.planes.front().distance_m, full.planes.front().distance_m);
  EXPECT_DOUBLE_EQ(sub.planes.back().distance_m, full.planes.back().distance_m);
  EXPECT_NEAR(sub.planes[1].distance_m, full.planes[21].distance_m, 1e-12);  // round(1·190/9) = 21
  EXPECT_EQ(full.subsampled(191).size(), 191u);
  EXPECT_EQ(full.subsampled(500).size(), 191u);
  EXPECT_EQ(full.subsampled(2).size(), 2u);
  EXPECT_THROW(full.subsampled(1), std::invalid_argument);
}

TEST(FocalSweepPlan, RejectsBadRanges) {
  const TwoLensOptics optics;
  EXPECT_THROW(FocalSweepPlan::uniform_distance(optics, 2.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(FocalSweepPlan::uniform_distance(optics, 1.0, 2.0, 0.0), std::invalid_argument);
  EXPECT_THROW(FocalSweepPlan::uniform_diopters(optics, 0.0, 2.0, 5), std::invalid_argument);
  EXPECT_THROW(FocalSweepPlan::depth_of_field_stepped(optics, 1.0, 1.0), std::invalid_argument);
}

TEST(FocalSweepPlan, DistancesInSweepOrder) {
  const TwoLensOptics optics;
  const auto plan = FocalSweepPlan::uniform_diopters(optics, 1.0, 4.0, 3);
  const auto d = plan.distances_m();
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0], 1.0);
  EXPECT_DOUBLE_EQ(d[1], 1.0 / 0.625);
  EXPECT_DOUBLE_EQ(d[2], 4.0);
}
