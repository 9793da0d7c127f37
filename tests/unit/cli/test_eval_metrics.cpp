#include <gtest/gtest.h>

#include <cmath>

#include "focusdepth/eval/eval_metrics.hpp"
#include "focusdepth/eval/thesis_results.hpp"

using namespace focusdepth;

namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
}

TEST(RoiStats, CoverageMeanStdAndErrorOverTheRegion) {
  cv::Mat depth(2, 4, CV_32F, cv::Scalar(9.0f));  // outside the region: ignored
  cv::Mat mask(2, 4, CV_8U, cv::Scalar(0));
  const float in_region[] = {1.9f, 2.1f, 2.3f, kNaNf};
  for (int c = 0; c < 4; ++c) {
    depth.at<float>(0, c) = in_region[c];
    mask.at<std::uint8_t>(0, c) = 255;
  }
  const RoiStats s = roi_stats(depth, mask, 2.0);
  EXPECT_EQ(s.pixels, 4u);
  EXPECT_EQ(s.known, 3u);
  EXPECT_DOUBLE_EQ(s.coverage, 0.75);
  EXPECT_NEAR(s.mean, 2.1, 1e-6);
  EXPECT_NEAR(s.stddev, std::sqrt((0.04 + 0.0 + 0.04) / 3.0), 1e-6);
  EXPECT_NEAR(s.error, 0.05, 1e-6);
}

TEST(RoiStats, NothingKnownGivesNaNNotZero) {
  cv::Mat depth(2, 2, CV_32F, cv::Scalar(kNaNf));
  const RoiStats s = roi_stats(depth, cv::Mat(2, 2, CV_8U, cv::Scalar(1)), 1.0);
  EXPECT_EQ(s.coverage, 0.0);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.error));
}

TEST(MaskWhereEqual, MatchesWithinToleranceAndNeverNaN) {
  cv::Mat gt = (cv::Mat_<float>(1, 4) << 1.0f, 1.00005f, 1.1f, kNaNf);
  const cv::Mat m = mask_where_equal(gt, 1.0, 1e-4);
  EXPECT_EQ(m.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(m.at<std::uint8_t>(0, 1), 255);
  EXPECT_EQ(m.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(m.at<std::uint8_t>(0, 3), 0);
}

TEST(Agreement, AnAffineImageOfTheTruthCorrelatesPerfectly) {
  cv::Mat truth(8, 8, CV_32F), estimate(8, 8, CV_32F);
  cv::RNG rng(3);
  for (int i = 0; i < 64; ++i) {
    truth.at<float>(i) = static_cast<float>(rng.uniform(1.0, 30.0));
    estimate.at<float>(i) = 0.5f * truth.at<float>(i) + 4.0f;
  }
  const Agreement a = agreement(estimate, truth);
  EXPECT_EQ(a.compared, 64u);
  EXPECT_NEAR(a.correlation, 1.0, 1e-9);
  EXPECT_NEAR(a.affine_rmse, 0.0, 1e-4);
  EXPECT_GT(a.rmse, 1.0);  // plain RMSE sees the scale and offset
}

TEST(Agreement, HandWorkedRmseAndCoverage) {
  const cv::Mat truth = (cv::Mat_<float>(1, 4) << 1, 2, 3, 4);
  const cv::Mat estimate = (cv::Mat_<float>(1, 4) << 2, 2, 1, kNaNf);
  const Agreement a = agreement(estimate, truth);
  EXPECT_EQ(a.compared, 3u);
  EXPECT_DOUBLE_EQ(a.coverage, 0.75);
  EXPECT_NEAR(a.rmse, std::sqrt((1.0 + 0.0 + 4.0) / 3.0), 1e-9);
  // x = (2,2,1), y = (1,2,3): mean x 5/3, mean y 2; cov = -1, var x = 2/3, var y = 2 → r = -1/sqrt(4/3)
  EXPECT_NEAR(a.correlation, -1.0 / std::sqrt(4.0 / 3.0), 1e-9);
  // residual of the best line: var y − cov²/var x = 2 − 1.5 = 0.5 over 3 pixels
  EXPECT_NEAR(a.affine_rmse, std::sqrt(0.5 / 3.0), 1e-9);
}

TEST(ThesisTables, AppendixBAndTable31AsPublished) {
  const auto b1 = thesis_table_b1();
  ASSERT_EQ(b1.size(), 61u);  // 1.0–6.0 m every 10 cm, 6.2–8.0 m every 20 cm
  EXPECT_EQ(b1.front().distance_cm, 100);
  EXPECT_EQ(b1.back().distance_cm, 800);
  const ThesisDistanceRow* r = thesis_table_b1_at(5.0);
  ASSERT_NE(r, nullptr);
  EXPECT_DOUBLE_EQ(r->error_pct, 0.26);
  EXPECT_DOUBLE_EQ(r->avg_cm, 498.69);
  EXPECT_EQ(thesis_table_b1_at(6.1), nullptr);
  for (std::size_t i = 1; i < b1.size(); ++i) EXPECT_GT(b1[i].distance_cm, b1[i - 1].distance_cm);
  ASSERT_EQ(thesis_table_3_1().size(), 3u);
  EXPECT_DOUBLE_EQ(thesis_table_3_1()[1].avg_cm, 208.65);
  EXPECT_DOUBLE_EQ(hci14_peers()[1].rmse, 4.85);
}
