#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "brake/obstacle_finder.hpp"
#include "config/config_error.hpp"

using namespace focusdepth;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
ObstacleParams whole_image(int min_pixels) {
  ObstacleParams p;
  p.roi = {0.0, 0.0, 1.0, 1.0};
  p.min_pixels = min_pixels;
  p.outlier_fraction = 0.0;
  return p;
}
}  // namespace

TEST(ObstacleFinder, NearestDepthWithEnoughSupport) {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(9.0f));
  depth(cv::Rect(40, 40, 20, 20)).setTo(3.0f);  // 400 px obstacle
  depth.at<float>(0, 0) = 0.7f;                  // a few outliers nearer
  depth.at<float>(0, 1) = 0.9f;
  const Obstacle o = find_nearest_obstacle(depth, cv::Mat(), whole_image(50));
  ASSERT_TRUE(o.found);
  EXPECT_FLOAT_EQ(static_cast<float>(o.distance_m), 3.0f);
  EXPECT_EQ(o.valid_pixels, 10000);
  EXPECT_EQ(o.support_pixels, 50);
}

TEST(ObstacleFinder, ObstacleSmallerThanMinPixelsIsIgnored) {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(9.0f));
  depth(cv::Rect(0, 0, 5, 5)).setTo(2.0f);  // 25 px
  const Obstacle o = find_nearest_obstacle(depth, cv::Mat(), whole_image(50));
  ASSERT_TRUE(o.found);
  EXPECT_FLOAT_EQ(static_cast<float>(o.distance_m), 9.0f);
}

TEST(ObstacleFinder, RoiExcludesOutsidePixels) {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(9.0f));
  depth(cv::Rect(0, 0, 20, 100)).setTo(1.0f);  // left strip, outside the ROI
  ObstacleParams p = whole_image(10);
  p.roi = {0.5, 0.0, 1.0, 1.0};
  const Obstacle o = find_nearest_obstacle(depth, cv::Mat(), p);
  ASSERT_TRUE(o.found);
  EXPECT_FLOAT_EQ(static_cast<float>(o.distance_m), 9.0f);
  EXPECT_EQ(o.valid_pixels, 50 * 100);
  EXPECT_EQ(roi_pixels({100, 100}, p.roi), cv::Rect(50, 0, 50, 100));
}

TEST(ObstacleFinder, NaNAndLowConfidenceAreNotEvidence) {
  cv::Mat depth(10, 10, CV_32F, cv::Scalar(kNaN));
  cv::Mat conf(10, 10, CV_32F, cv::Scalar(0.1f));
  depth(cv::Rect(0, 0, 10, 3)).setTo(2.0f);
  conf(cv::Rect(0, 0, 10, 2)).setTo(0.9f);  // 20 confident px of the 30 with depth
  ObstacleParams p = whole_image(25);
  p.min_confidence = 0.5;
  Obstacle o = find_nearest_obstacle(depth, conf, p);
  EXPECT_FALSE(o.found);
  EXPECT_EQ(o.valid_pixels, 20);
  p.min_pixels = 20;
  o = find_nearest_obstacle(depth, conf, p);
  EXPECT_TRUE(o.found);
}

TEST(ObstacleFinder, OutlierFractionScalesSupportWithCoverage) {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(9.0f));
  depth(cv::Rect(0, 0, 10, 10)).setTo(2.0f);  // 100 px = 1 %
  ObstacleParams p = whole_image(10);
  p.outlier_fraction = 0.05;  // needs 500 px
  EXPECT_FLOAT_EQ(static_cast<float>(find_nearest_obstacle(depth, cv::Mat(), p).distance_m), 9.0f);
  p.outlier_fraction = 0.005;  // needs 50 px
  EXPECT_FLOAT_EQ(static_cast<float>(find_nearest_obstacle(depth, cv::Mat(), p).distance_m), 2.0f);
}

TEST(ObstacleFinder, BeyondMaxRangeIsFarNotObstacle) {
  cv::Mat depth(10, 10, CV_32F, cv::Scalar(50.0f));
  ObstacleParams p = whole_image(1);
  p.max_range_m = 20;
  const Obstacle o = find_nearest_obstacle(depth, cv::Mat(), p);
  EXPECT_FALSE(o.found);
  EXPECT_EQ(o.far_pixels, 100);
  EXPECT_EQ(o.free_pixels(15.0), 100);
}

TEST(ObstacleFinder, InfinityIsObservedFreeAndNaNIsNot) {
  cv::Mat depth(10, 10, CV_32F, cv::Scalar(kNaN));
  depth.row(0).setTo(std::numeric_limits<float>::infinity());  // beyond the sweep: 10 px
  depth.row(1).setTo(8.0f);                                    // 10 px at 8 m
  depth.row(2).setTo(3.0f);                                    // 10 px at 3 m
  depth.row(3).setTo(-std::numeric_limits<float>::infinity()); // nonsense: unknown
  depth.row(4).setTo(0.0f);                                    // nonsense: unknown
  cv::Mat conf(10, 10, CV_32F, cv::Scalar(1.0f));
  conf.at<float>(0, 0) = kNaN;  // a NaN confidence is no evidence either
  ObstacleParams p = whole_image(5);
  p.max_range_m = 9.5;
  p.min_confidence = 0.5;
  const Obstacle o = find_nearest_obstacle(depth, conf, p);
  EXPECT_EQ(o.roi_pixels, 100);
  EXPECT_EQ(o.far_pixels, 9);
  EXPECT_EQ(o.valid_pixels, 20);
  ASSERT_TRUE(o.found);
  EXPECT_FLOAT_EQ(static_cast<float>(o.distance_m), 3.0f);
  EXPECT_EQ(o.free_pixels(5.0), 19);  // +inf and the 8 m row
  EXPECT_EQ(o.free_pixels(8.0), 9);   // strictly beyond
  EXPECT_EQ(o.free_pixels(1.0), 29);
}

TEST(ObstacleFinder, RejectsWrongTypes) {
  EXPECT_THROW(find_nearest_obstacle(cv::Mat(4, 4, CV_8U), cv::Mat(), whole_image(1)), InputError);
  EXPECT_THROW(find_nearest_obstacle(cv::Mat(4, 4, CV_32F), cv::Mat(3, 4, CV_32F), whole_image(1)), InputError);
  EXPECT_THROW(find_nearest_obstacle(cv::Mat(), cv::Mat(), whole_image(1)), InputError);
}
