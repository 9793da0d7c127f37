// The end-peak rule with the far end told apart: +inf (beyond the sweep) only for localised curves peaking at the
// far plane; near-end peaks and flat curves stay unknown.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "depth/depth_estimator.hpp"
#include "depth/end_peaks.hpp"

using namespace focusdepth;

namespace {

// Four cells: a far-end peak with a sharp curve, the same with a flat one, a near-end peak, an inner peak.
DepthMap four_cells(int n) {
  DepthMap m;
  m.metric = true;
  m.depth = (cv::Mat_<float>(1, 4) << 10.0f, 10.0f, 0.5f, 3.0f);
  m.confidence = (cv::Mat_<float>(1, 4) << 0.8f, 0.1f, 0.8f, 0.8f);
  m.sigma2 = (cv::Mat_<float>(1, 4) << 0.04f, 0.9f, 0.04f, 0.04f);
  m.peak_index = (cv::Mat_<float>(1, 4) << static_cast<float>(n), static_cast<float>(n), 1.0f, 5.0f);
  return m;
}

}  // namespace

TEST(EndPeaks, FarEndIsBeyondTheSweepNearEndIsUnknown) {
  const std::vector<double> near_to_far = {0.5, 1.0, 2.0, 3.0, 5.0, 10.0};
  DepthMap m = four_cells(6);
  mark_sweep_end_peaks(m, 6, near_to_far, DepthThreshold::parse("fixed:0.3"));
  EXPECT_TRUE(std::isinf(m.depth.at<float>(0, 0)) && m.depth.at<float>(0, 0) > 0);
  EXPECT_NEAR(m.confidence.at<float>(0, 0), 0.8f, 1e-6);  // 1 − √0.04
  EXPECT_TRUE(std::isnan(m.depth.at<float>(0, 1)));       // flat: the threshold refuses it, far end or not
  EXPECT_EQ(m.confidence.at<float>(0, 1), 0.0f);
  EXPECT_TRUE(std::isnan(m.depth.at<float>(0, 2)));       // nearer than the near plane: no evidence of anything
  EXPECT_EQ(m.depth.at<float>(0, 3), 3.0f);
  EXPECT_DOUBLE_EQ(m.coverage, 0.25);  // finite depths only

  // A sweep run far to near: the far end is plane 1.
  DepthMap r = four_cells(6);
  r.peak_index = (cv::Mat_<float>(1, 4) << 1.0f, 1.0f, 6.0f, 5.0f);
  mark_sweep_end_peaks(r, 6, {10.0, 5.0, 3.0, 2.0, 1.0, 0.5}, DepthThreshold::parse("fixed:0.3"));
  EXPECT_TRUE(std::isinf(r.depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(r.depth.at<float>(0, 2)));

  // Without distances (frame-index units) there is no "far": every end peak unknown.
  DepthMap index = four_cells(6);
  index.metric = false;
  mark_sweep_end_peaks(index, 6, {}, DepthThreshold::parse("fixed:0.3"));
  EXPECT_TRUE(std::isnan(index.depth.at<float>(0, 0)));
  EXPECT_EQ(index.depth.at<float>(0, 3), 3.0f);
}

TEST(EndPeaks, EstimatorMarksASurfaceBeyondTheFarPlane) {
  // Heisenberg on synthetic curves: left column peaks inside the sweep, right column rises to its last plane.
  const std::vector<double> d = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0};
  DepthEstimator e(DepthMethod::heisenberg, cv::Size(2, 1), 8, d, std::nullopt, FocusCurveFitOptions{}, true, true);
  for (int p = 1; p <= 8; ++p) {
    cv::Mat fm(1, 2, CV_32F);
    fm.at<float>(0, 0) = static_cast<float>(std::exp(-0.5 * (p - 4) * (p - 4)));
    fm.at<float>(0, 1) = static_cast<float>(std::exp(-0.5 * (p - 8.5) * (p - 8.5)));
    e.add(p, fm);
  }
  const DepthMap m = e.finish(DepthThreshold::parse("fixed:0.3"));
  EXPECT_NEAR(m.depth.at<float>(0, 0), 1.5f, 0.2f);
  EXPECT_TRUE(std::isinf(m.depth.at<float>(0, 1))) << m.depth.at<float>(0, 1);
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);
  // With no threshold there is no end-peak rule: the far cell reads its last plane, as before.
  const DepthMap raw = e.finish(DepthThreshold{});
  EXPECT_NEAR(raw.depth.at<float>(0, 1), 10.0f, 1e-4f);
}
