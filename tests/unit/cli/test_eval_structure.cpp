// `focusdepth eval --structure`: the Aloe scene built from opencv-doc's files, and a small render of it that must
// reach the target (mean abs rel error <= 10 % at >= 70 % coverage) with margin.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "focusdepth/eval/eval_structure.hpp"
#include "program/error.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

TEST(EvalStructure, DisparityBecomesDepthInTheRange) {
  const StructureScene s = make_structure_scene(kStructurePhoto, kStructureDisparity, 160);
  ASSERT_TRUE(s.scene.depth_map);
  EXPECT_EQ(s.scene.image_size.width, 160);
  EXPECT_EQ(s.truth.size(), s.scene.image_size);
  double lo = 0, hi = 0;
  cv::Mat known = s.truth == s.truth;
  cv::minMaxLoc(s.truth, &lo, &hi, nullptr, nullptr, known);
  EXPECT_NEAR(lo, kStructureNearM, 1e-4);
  EXPECT_NEAR(hi, kStructureFarM, 1e-3);
  const double known_fraction = cv::countNonZero(known) / static_cast<double>(known.total());
  EXPECT_GT(known_fraction, 0.9);  // Aloe's unknown pixels are its occlusions: a few percent
  EXPECT_LT(known_fraction, 1.0);  // ... but some: they must stay out of the comparison
  // The rendered surface has no holes; where the truth is known, it is the truth.
  const cv::Mat& d = s.scene.depth_map->depth;
  EXPECT_EQ(cv::countNonZero(d == d), static_cast<int>(d.total()));
  EXPECT_EQ(cv::norm(d, s.truth, cv::NORM_INF, known), 0.0);
  // Nearer (larger disparity) really is nearer: the stem of the plant is before the background at the edges.
  EXPECT_LT(cv::mean(s.truth(cv::Rect(70, 50, 20, 30)), known(cv::Rect(70, 50, 20, 30)))[0],
            cv::mean(s.truth.col(2), known.col(2))[0]);
}

TEST(EvalStructure, MissingFilesAreNamed) {
  try {
    make_structure_scene("/nonexistent/photo.jpg", kStructureDisparity, 160);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/photo.jpg"), std::string::npos);
  }
}

// A 160 px render, pillbox_gaussian PSF, Heisenberg on the 5 cm sweep at full coverage and with auto: the issue's
// target (measured 7.9 % at 100 %, and 5.8 % at 76.7 % with auto; a bias of the estimator, a wrong truth, a
// misregistered depth map or an auto rule stricter than the structure needs would break it).
TEST(EvalStructure, HeisenbergMeetsTheTargetOnASmallRender) {
  StructureScene s = make_structure_scene(kStructurePhoto, kStructureDisparity, 160);
  s.scene.psf.shape = PsfShape::pillbox_gaussian;
  const FocalSweepPlan plan = FocalSweepPlan::uniform_distance(TwoLensOptics(OpticsParams{}), 0.5, 10.0, 0.05);
  SweepDepthOptions o;
  o.method = DepthMethod::heisenberg;
  const StructureResult r = run_structure_scene(s, plan, o, 1);
  EXPECT_NEAR(r.compared, 0.968, 0.01);  // Aloe's known disparity at this size: the unknown 3 % are not compared
  EXPECT_GE(r.coverage, 0.70);
  EXPECT_LE(r.mean_abs_rel, 0.10);
  EXPECT_LE(r.median_abs_rel, 0.04);  // measured 2.3 %: most of the map is right, the mean is its edges
  o.threshold = DepthThreshold::parse("auto");
  const StructureResult kept = run_structure_scene(s, plan, o, 1);
  // Measured 76.7 % (at 320 px auto kept 51 % before it took lumpy peaks inside the sweep, 79 % now).
  EXPECT_GE(kept.coverage, 0.70);
  EXPECT_LE(kept.mean_abs_rel, r.mean_abs_rel);  // what auto drops is worse than what it keeps
}
