#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "config/config_error.hpp"
#include "focus_measure_core.hpp"

using namespace focusdepth;

namespace {
FocusMeasureParams vwc() {
  FocusMeasureParams p;
  p.window = 16;
  p.stride = 2;
  return p;
}
}  // namespace

TEST(FocusWorkerCore, SharperFrameScoresHigherAndIsCounted) {
  FocusWorkerCore core(vwc());
  cv::Mat sharp(64, 80, CV_8U);
  cv::randu(sharp, 0, 255);
  cv::Mat blurred;
  cv::blur(sharp, blurred, cv::Size(7, 7));
  cv::Mat fm_sharp, fm_blurred;
  EXPECT_FALSE(core.process(sharp, "sweep 1 plane 1", fm_sharp).has_value());
  EXPECT_FALSE(core.process(blurred, "sweep 1 plane 2", fm_blurred).has_value());
  ASSERT_EQ(fm_sharp.type(), CV_32F);
  EXPECT_EQ(fm_sharp.size(), cv::Size(40, 32));  // stride 2
  EXPECT_GT(cv::mean(fm_sharp)[0], 2 * cv::mean(fm_blurred)[0]);
  EXPECT_EQ(core.counters().received, 2u);
  EXPECT_EQ(core.counters().processed, 2u);
  EXPECT_EQ(core.counters().errors, 0u);
}

TEST(FocusWorkerCore, RejectedFramesAreCountedWithTheirLabel) {
  FocusWorkerCore core(vwc());
  cv::Mat fm;
  const auto error = core.process(cv::Mat(4, 4, CV_8U, cv::Scalar(0)), "sweep 2 plane 5", fm);  // below the window
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find("sweep 2 plane 5: "), std::string::npos) << *error;
  core.count_error("sweep 2 plane 6: frame: 100 bytes for 640x480 MONO8");
  EXPECT_EQ(core.counters().received, 2u);
  EXPECT_EQ(core.counters().processed, 0u);
  EXPECT_EQ(core.counters().errors, 2u);
  EXPECT_EQ(core.counters().last_error, "sweep 2 plane 6: frame: 100 bytes for 640x480 MONO8");
}

TEST(FocusWorkerConfig, ReadsAndRejectsUnknownKeys) {
  auto s = YamlSection::from_string("queue_capacity: 4\nstatus_period_s: 0.5\n", "l.yaml");
  const FocusWorkerConfig c = FocusWorkerConfig::from_yaml(s);
  EXPECT_EQ(c.queue_capacity, 4);
  EXPECT_DOUBLE_EQ(c.status_period_s, 0.5);
  auto bad = YamlSection::from_string("queue: 4\n", "l.yaml");
  EXPECT_THROW(FocusWorkerConfig::from_yaml(bad), ConfigError);
  auto range = YamlSection::from_string("queue_capacity: 0\n", "l.yaml");
  EXPECT_THROW(FocusWorkerConfig::from_yaml(range), ConfigError);
}
