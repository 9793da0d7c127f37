#include <gtest/gtest.h>

#include <cmath>

#include "sim/defocus_blur.hpp"

using namespace focusdepth;

namespace {

struct Moments {
  double mass, mean_x, mean_y, var_x, var_y;
};

Moments moments_of(const cv::Mat& m) {
  Moments r{0, 0, 0, 0, 0};
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const double w = m.at<float>(y, x);
      r.mass += w;
      r.mean_x += w * x;
      r.mean_y += w * y;
    }
  r.mean_x /= r.mass;
  r.mean_y /= r.mass;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const double w = m.at<float>(y, x);
      r.var_x += w * (x - r.mean_x) * (x - r.mean_x);
      r.var_y += w * (y - r.mean_y) * (y - r.mean_y);
    }
  r.var_x /= r.mass;
  r.var_y /= r.mass;
  return r;
}

}  // namespace

// A point blurred by sigma must keep its mass and position and spread with variance sigma², on the direct path
// (sigma <= 4) and on the down-sampled one alike.
class DefocusBlurPoint : public ::testing::TestWithParam<double> {};

TEST_P(DefocusBlurPoint, HasTheRequestedVariance) {
  const double sigma = GetParam();
  const int n = 2 * defocus_margin_px(sigma) + 41;
  cv::Mat point = cv::Mat::zeros(n, n, CV_32FC1);
  point.at<float>(n / 2, n / 2 + 3) = 1.0f;  // off the grid's centre, so odd alignments are exercised
  cv::Mat out;
  defocus_blur(point, out, sigma);
  ASSERT_EQ(out.size(), point.size());
  const Moments m = moments_of(out);
  EXPECT_NEAR(m.mass, 1.0, 0.01);
  EXPECT_NEAR(m.mean_x, n / 2 + 3, 0.5);
  EXPECT_NEAR(m.mean_y, n / 2, 0.5);
  EXPECT_NEAR(std::sqrt(m.var_x), sigma, 0.06 * sigma + 0.05);
  EXPECT_NEAR(std::sqrt(m.var_y), sigma, 0.06 * sigma + 0.05);
}

INSTANTIATE_TEST_SUITE_P(Sigmas, DefocusBlurPoint, ::testing::Values(0.8, 2.0, 4.0, 5.0, 9.0, 23.0, 60.0));

TEST(DefocusBlur, RegionMatchesTheWholeBlurAndChannelsAreBlurredAlike) {
  cv::Mat src(200, 260, CV_32FC2);
  cv::randu(src, 0.0, 1.0);
  for (double sigma : {1.5, 12.0}) {
    cv::Mat whole, part;
    defocus_blur(src, whole, sigma);
    const cv::Rect want(37, 21, 101, 77);
    defocus_blur(src, part, sigma, want);
    ASSERT_EQ(part.size(), want.size());
    EXPECT_LT(cv::norm(part, whole(want), cv::NORM_INF), 1e-5) << sigma;
    // Each channel blurred separately gives the same.
    cv::Mat channels[2];
    cv::split(src, channels);
    cv::Mat single;
    defocus_blur(channels[1], single, sigma);
    cv::Mat whole_channels[2];
    cv::split(whole, whole_channels);
    EXPECT_LT(cv::norm(single, whole_channels[1], cv::NORM_INF), 1e-5) << sigma;
  }
}

TEST(DefocusBlur, TinySigmaCopies) {
  cv::Mat src(10, 10, CV_32FC1);
  cv::randu(src, 0.0, 1.0);
  cv::Mat out;
  defocus_blur(src, out, 0.1);
  EXPECT_EQ(cv::norm(src, out, cv::NORM_INF), 0.0);
}
