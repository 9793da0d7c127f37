#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "offline/sweep_depth.hpp"

using namespace focusdepth;

TEST(UpsampleNearest, EachGridCellCoversItsStrideBlockAndNaNStays) {
  cv::Mat grid = (cv::Mat_<float>(2, 3) << 1, 2, 3, 4, std::numeric_limits<float>::quiet_NaN(), 6);
  const cv::Mat up = upsample_nearest(grid, cv::Size(5, 4), 2);  // width 5: the last column is clamped
  ASSERT_EQ(up.size(), cv::Size(5, 4));
  EXPECT_EQ(up.at<float>(0, 0), 1);
  EXPECT_EQ(up.at<float>(1, 1), 1);
  EXPECT_EQ(up.at<float>(0, 2), 2);
  EXPECT_EQ(up.at<float>(0, 4), 3);
  EXPECT_EQ(up.at<float>(3, 0), 4);
  EXPECT_TRUE(std::isnan(up.at<float>(2, 2)));
  EXPECT_TRUE(std::isnan(up.at<float>(3, 3)));
  EXPECT_EQ(up.at<float>(3, 4), 6);
}

TEST(RejectSweepEndPeaks, OnlyCellsPeakingAtTheFirstOrLastPlane) {
  DepthMap m;
  m.depth = (cv::Mat_<float>(1, 4) << 0.5f, 2.0f, 10.0f, 3.0f);
  m.confidence = cv::Mat(1, 4, CV_32F, cv::Scalar(0.9f));
  m.peak_index = (cv::Mat_<float>(1, 4) << 1.0f, 31.0f, 191.0f, 1.4f);
  m.sigma2 = cv::Mat(1, 4, CV_32F, cv::Scalar(0.01f));
  m.coverage = 1.0;
  DepthMap full = m;  // deep copy (cv::Mat assignment shares pixels)
  full.depth = m.depth.clone();
  full.confidence = m.confidence.clone();
  reject_sweep_end_peaks(m, 191);
  EXPECT_TRUE(std::isnan(m.depth.at<float>(0, 0)));
  EXPECT_EQ(m.depth.at<float>(0, 1), 2.0f);
  EXPECT_TRUE(std::isnan(m.depth.at<float>(0, 2)));
  EXPECT_EQ(m.depth.at<float>(0, 3), 3.0f);  // refined off the end plane: a real peak
  EXPECT_EQ(m.confidence.at<float>(0, 0), 0.0f);
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);

  // rejected_depth: the same rule plus a threshold, leaving its input alone
  const cv::Mat r = rejected_depth(full, DepthThreshold::parse("fixed:0.02"), 191, true);
  EXPECT_TRUE(std::isnan(r.at<float>(0, 0)));
  EXPECT_EQ(r.at<float>(0, 1), 2.0f);
  EXPECT_EQ(full.depth.at<float>(0, 0), 0.5f);
  const cv::Mat strict = rejected_depth(full, DepthThreshold::parse("fixed:0.001"), 191, false);
  EXPECT_TRUE(std::isnan(strict.at<float>(0, 1)));
}

TEST(EstimateSweepDepth, StreamsFramesAndFindsTheSharpPlane) {
  // Plane 3 of 5 is a sharp random texture, the others are blurred copies: depth = the plane-3 distance.
  cv::Mat sharp(64, 64, CV_8U);
  cv::RNG rng(7);
  rng.fill(sharp, cv::RNG::UNIFORM, 0, 255);
  const std::vector<double> distances = {1.0, 1.5, 2.0, 2.5, 3.0};
  int fetched = 0;
  FrameSource src;
  src.name = [](int p) { return "plane " + std::to_string(p); };
  src.load = [&](int plane) {
    ++fetched;
    cv::Mat f;
    const int k = 2 * std::abs(plane - 3) + 1;  // box blur growing away from plane 3
    cv::blur(sharp, f, cv::Size(k, k));
    return f;
  };
  SweepDepthOptions o;
  const SweepDepth r = estimate_sweep_depth(5, src, distances, o);
  EXPECT_EQ(fetched, 5);
  ASSERT_EQ(r.depth.size(), cv::Size(64, 64));
  EXPECT_TRUE(r.grid.metric);
  cv::Mat inner = r.depth(cv::Rect(16, 16, 32, 32));
  int near_two = 0;
  for (int i = 0; i < static_cast<int>(inner.total()); ++i)
    near_two += std::abs(inner.at<float>(i / 32, i % 32) - 2.0f) < 0.25f ? 1 : 0;
  EXPECT_GT(near_two, static_cast<int>(0.9 * inner.total()));
  EXPECT_EQ(r.all_in_focus.type(), CV_8U);
}

TEST(EstimateSweepDepth, ABadFrameIsAnInputErrorNamingIt) {
  FrameSource src;
  src.name = [](int p) { return "frame_" + std::to_string(p) + ".png"; };
  src.load = [](int plane) { return plane == 2 ? cv::Mat(8, 8, CV_8UC3) : cv::Mat(64, 64, CV_8U, cv::Scalar(3)); };
  try {
    estimate_sweep_depth(4, src, {}, SweepDepthOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_2.png"), std::string::npos) << e.what();
  }
}

TEST(EstimateSweepDepth, TheFilterRunsOnTheDepthGridAfterTheRejection) {
  // A noisy texture sharp at plane 3 on the left half and plane 6 on the right: the refined depths scatter from
  // cell to cell, which the median evens out; the edge and the coverage stay.
  cv::Mat sharp(64, 64, CV_8U);
  cv::RNG rng(11);
  rng.fill(sharp, cv::RNG::UNIFORM, 0, 255);
  FrameSource src;
  src.name = [](int p) { return "plane " + std::to_string(p); };
  src.load = [&](int plane) {
    cv::Mat f(sharp.size(), CV_8U);
    for (int half = 0; half < 2; ++half) {
      const cv::Rect side(half * 32, 0, 32, 64);
      const int k = 2 * std::abs(plane - (half ? 6 : 3)) + 1;
      cv::Mat blurred;
      cv::blur(sharp, blurred, cv::Size(k, k));
      blurred(side).copyTo(f(side));
    }
    return f;
  };
  SweepDepthOptions o;
  o.threshold = DepthThreshold::parse("fixed:0.5");
  o.all_in_focus = false;
  const SweepDepth plain = estimate_sweep_depth(8, src, {}, o);
  o.filter = DepthFilter::parse("median:5");
  const SweepDepth filtered = estimate_sweep_depth(8, src, {}, o);
  const cv::Mat expected = filter_depth(plain.grid.depth, o.filter);
  ASSERT_EQ(filtered.grid.depth.size(), expected.size());
  int changed = 0;
  for (int y = 0; y < expected.rows; ++y)
    for (int x = 0; x < expected.cols; ++x) {
      const float e = expected.at<float>(y, x), got = filtered.grid.depth.at<float>(y, x);
      EXPECT_TRUE(std::isnan(e) ? std::isnan(got) : got == e) << y << "," << x;
      changed += std::isnan(e) || e == plain.grid.depth.at<float>(y, x) ? 0 : 1;
    }
  EXPECT_GT(changed, 0) << "the sweep must give the median something to do";
  EXPECT_EQ(filtered.grid.coverage, plain.grid.coverage);
  // The output at frame resolution is the filtered grid's.
  EXPECT_EQ(filtered.depth.at<float>(20, 20), filtered.grid.depth.at<float>(10, 10));
}
