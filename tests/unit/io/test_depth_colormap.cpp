#include <gtest/gtest.h>

#include "io/depth_colormap.hpp"

using namespace focusdepth;

namespace {
cv::Mat horizontal_ramp(int rows, int cols, float lo, float hi) {
  cv::Mat m(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<float>(r, c) = lo + (hi - lo) * c / (cols - 1.0f);
  return m;
}
}  // namespace

TEST(DepthColormap, UnknownIsBlackNearIsWarmAndAScaleBarIsAdded) {
  cv::Mat d = horizontal_ramp(40, 200, 1.0f, 8.0f);
  d(cv::Rect(90, 10, 20, 20)).setTo(std::numeric_limits<float>::quiet_NaN());
  const cv::Mat img = render_depth_colormap(d);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 200);
  EXPECT_GT(img.rows, d.rows + 20) << "room for the scale bar below the map";
  EXPECT_EQ(img.at<cv::Vec3b>(20, 100), cv::Vec3b(0, 0, 0));
  const cv::Vec3b near = img.at<cv::Vec3b>(5, 0), far = img.at<cv::Vec3b>(5, 199);
  EXPECT_GT(near[2], near[0]) << "near: more red than blue";
  EXPECT_GT(far[0], far[2]) << "far: more blue than red";
  // The scale bar has dark label pixels (ticks, text) on its white background.
  const cv::Mat bar = img(cv::Rect(0, d.rows, img.cols, img.rows - d.rows));
  int dark = 0;
  for (int r = 0; r < bar.rows; ++r)
    for (int c = 0; c < bar.cols; ++c)
      if (const cv::Vec3b v = bar.at<cv::Vec3b>(r, c); v[0] < 100 && v[1] < 100 && v[2] < 100) ++dark;
  EXPECT_GT(dark, 20);
}

TEST(DepthColormap, BeyondTheSweepHasItsOwnGrey) {
  cv::Mat d = horizontal_ramp(40, 200, 1.0f, 8.0f);
  d(cv::Rect(0, 0, 20, 20)).setTo(std::numeric_limits<float>::infinity());
  d(cv::Rect(40, 0, 20, 20)).setTo(std::numeric_limits<float>::quiet_NaN());
  const cv::Mat img = render_depth_colormap(d);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 10), cv::Vec3b(160, 160, 160));
  EXPECT_EQ(img.at<cv::Vec3b>(10, 50), cv::Vec3b(0, 0, 0));
  EXPECT_NE(img.at<cv::Vec3b>(30, 10), cv::Vec3b(160, 160, 160));  // below the square: the ramp's colour
  // +inf does not stretch the scale: the far end of the ramp is still the colour map's far colour.
  const cv::Vec3b far = img.at<cv::Vec3b>(30, 199);
  EXPECT_GT(far[0], far[2]);
}

TEST(DepthColormap, FixedRangeClampsAndAllNaNStillRenders) {
  DepthColormapStyle s;
  s.min_value = 2.0;
  s.max_value = 4.0;
  const cv::Mat a = render_depth_colormap(horizontal_ramp(10, 160, 0.0f, 1.0f), s);   // all below the range
  EXPECT_EQ(a.at<cv::Vec3b>(5, 0), a.at<cv::Vec3b>(5, 159));
  cv::Mat nan(10, 160, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  s.metric = false;
  const cv::Mat b = render_depth_colormap(nan, s);
  EXPECT_EQ(b.at<cv::Vec3b>(5, 80), cv::Vec3b(0, 0, 0));
  EXPECT_THROW(render_depth_colormap(cv::Mat(3, 3, CV_8U)), std::invalid_argument);
}

TEST(NiceTicks, OneTwoFiveSteps) {
  EXPECT_EQ(nice_ticks(0.5, 10.0, 5), (std::vector<double>{2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(1.0, 30.0, 3), (std::vector<double>{10, 20, 30}));
  const auto t = nice_ticks(0.93, 1.07, 3);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0], 0.95, 1e-12);
  EXPECT_NEAR(t[2], 1.05, 1e-12);
}
