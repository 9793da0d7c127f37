// The depth post-filter: a k×k median over the kept cells removes isolated wrong peaks, keeps a step edge where it
// is, and never turns an unknown cell into a depth or a depth into an unknown.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../error_of.hpp"
#include "depth/depth_filter.hpp"

using namespace focusdepth;
using focusdepth::test::error_of;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 40×40 index map: plane 8 on the left half, plane 22 on the right (a depth edge at x = 20).
cv::Mat step_map() {
  cv::Mat m(40, 40, CV_32F, cv::Scalar(8.0f));
  m(cv::Rect(20, 0, 20, 40)).setTo(22.0f);
  return m;
}

// Salt noise: `count` cells set to a wrong plane (1 or 30, the ends a texture-poor cell's argmax falls on), no two
// within 2 cells of each other so that each is isolated in a 5×5 window.
cv::Mat with_salt(cv::Mat m, int count, std::uint32_t seed, std::vector<cv::Point>& where) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pos(0, m.cols - 1);
  while (static_cast<int>(where.size()) < count) {
    const cv::Point p(pos(rng), pos(rng));
    bool isolated = true;
    for (const auto& q : where) isolated = isolated && (std::abs(p.x - q.x) > 2 || std::abs(p.y - q.y) > 2);
    if (!isolated) continue;
    where.push_back(p);
    m.at<float>(p) = where.size() % 2 ? 1.0f : 30.0f;
  }
  return m;
}

double rmse(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L2) / std::sqrt(a.total()); }

}  // namespace

TEST(DepthFilter, ParsesAndRoundTrips) {
  EXPECT_FALSE(DepthFilter::parse("none").active());
  const DepthFilter f = DepthFilter::parse("median:5");
  EXPECT_EQ(f.kind, DepthFilter::Kind::median);
  EXPECT_EQ(f.size, 5);
  EXPECT_EQ(f.to_string(), "median:5");
  EXPECT_EQ(DepthFilter::parse(f.to_string()).size, 5);
  EXPECT_EQ(DepthFilter::parse("none").to_string(), "none");
}

TEST(DepthFilter, RejectsBadSpecsNamingThem) {
  for (const char* bad : {"median", "median:", "median:4", "median:1", "median:17", "median:3x", "mean:3", ""}) {
    const std::string e = error_of([&] { DepthFilter::parse(bad); });
    EXPECT_NE(e.find(std::string("depth filter '") + bad + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("median:K"), std::string::npos) << e;
  }
}

TEST(DepthFilter, MedianRemovesIsolatedSaltAndKeepsTheEdge) {
  const cv::Mat truth = step_map();
  std::vector<cv::Point> salt;
  const cv::Mat noisy = with_salt(truth.clone(), 40, 7, salt);
  ASSERT_GT(rmse(noisy, truth), 2.0);  // the salt is a real error
  for (int k : {3, 5}) {
    const cv::Mat out = filter_depth(noisy, DepthFilter::parse("median:" + std::to_string(k)));
    // Every salt cell is back at its region's plane, and the edge has not moved: the result is the truth exactly.
    for (const auto& p : salt) EXPECT_EQ(out.at<float>(p), truth.at<float>(p)) << "k " << k << " at " << p;
    EXPECT_EQ(cv::countNonZero(out != truth), 0) << "k " << k;
  }
  // No filter: the map as it was.
  EXPECT_EQ(cv::countNonZero(filter_depth(noisy, DepthFilter{}) != noisy), 0);
}

TEST(DepthFilter, UnknownCellsStayUnknownAndDoNotVote) {
  cv::Mat m = step_map();
  // A 3×3 block of unknowns inside the left region, and a salt cell whose 3×3 window is mostly unknown.
  m(cv::Rect(4, 4, 3, 3)).setTo(kNaN);
  m.at<float>(5, 7) = 30.0f;  // right beside the block: 3 unknown neighbours, 5 at plane 8
  const cv::Mat out = filter_depth(m, DepthFilter::parse("median:3"));
  for (int y = 4; y < 7; ++y)
    for (int x = 4; x < 7; ++x) EXPECT_TRUE(std::isnan(out.at<float>(y, x))) << y << "," << x;
  EXPECT_EQ(out.at<float>(5, 7), 8.0f);                               // the unknowns are no votes for anything
  EXPECT_EQ(cv::countNonZero(out == out), cv::countNonZero(m == m));  // coverage unchanged (NaN != NaN)
}

TEST(DepthFilter, BeyondTheSweepIsTheFarthestVote) {
  const float inf = std::numeric_limits<float>::infinity();
  // A row of metric depths: a cell beyond the sweep among finite ones is outvoted, and a region beyond the sweep
  // stays beyond it.
  cv::Mat m = (cv::Mat_<float>(1, 7) << 2.0f, 2.0f, inf, 2.0f, inf, inf, inf);
  const cv::Mat out = filter_depth(m, DepthFilter::parse("median:3"));
  EXPECT_EQ(out.at<float>(0, 2), 2.0f);
  EXPECT_EQ(out.at<float>(0, 5), inf);
  EXPECT_EQ(out.at<float>(0, 6), inf);
}
