// Which wavelet level the focus measure starts at for a sweep: the planes' spacing in pixels of blur decides.
#include <gtest/gtest.h>

#include "depth/sweep_focus_level.hpp"
#include "optics/focal_sweep_plan.hpp"

using namespace focusdepth;

namespace {

const TwoLensOptics kOptics{OpticsParams{}};

std::vector<double> depth_of_field_stepped(int frames) {
  return FocalSweepPlan::depth_of_field_stepped(kOptics, 0.5, 10.0).subsampled(frames).distances_m();
}

}  // namespace

TEST(SweepFocusLevel, GapIsTheMedianBlurBetweenNeighbouringPlanes) {
  const BlurProfile blur = BlurProfile::from_optics(kOptics);
  // Planes every 0.1 dpt: s * 0.1 px apart, whatever their order.
  const std::vector<double> d = {1.0 / 1.0, 1.0 / 1.1, 1.0 / 1.2, 1.0 / 1.3};
  EXPECT_NEAR(median_plane_gap_px(blur, d), 0.1 * blur.scale_px_per_dpt, 1e-9);
  EXPECT_NEAR(median_plane_gap_px(blur, {d.rbegin(), d.rend()}), 0.1 * blur.scale_px_per_dpt, 1e-9);
  EXPECT_EQ(median_plane_gap_px(blur, {2.0}), 0.0);
  EXPECT_EQ(median_plane_gap_px(blur, {}), 0.0);
}

TEST(SweepFocusLevel, SparseSweepsStartAtACoarserLevel) {
  const BlurProfile blur = BlurProfile::from_optics(kOptics);
  // The depth-of-field-stepped plan at 1 px: its 40 planes are ~2 px apart, 10 of them ~8 px.
  EXPECT_NEAR(median_plane_gap_px(blur, depth_of_field_stepped(40)), 2.0, 0.3);
  EXPECT_NEAR(median_plane_gap_px(blur, depth_of_field_stepped(10)), 8.0, 1.0);
  EXPECT_EQ(focus_first_level_for_sweep(blur, depth_of_field_stepped(40)), 1);
  EXPECT_EQ(focus_first_level_for_sweep(blur, depth_of_field_stepped(20)), kSparseSweepFirstLevel);
  EXPECT_EQ(focus_first_level_for_sweep(blur, depth_of_field_stepped(10)), kSparseSweepFirstLevel);
  // The thesis's dense sweep (every 5 cm) and one plane: level 1.
  EXPECT_EQ(focus_first_level_for_sweep(blur, FocalSweepPlan::uniform_distance(kOptics, 0.5, 10.0, 0.05).distances_m()), 1);
  EXPECT_EQ(focus_first_level_for_sweep(blur, {1.0}), 1);
}
