#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "config/config_error.hpp"
#include "focus_measure/focus_measure_core.hpp"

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

TEST(FocusWorkerCore, CountsLostFramesAsErrorsNotReceived) {
  FocusWorkerCore core(vwc());
  core.count_lost(
      3, "3 zero-copy frame(s) before sweep 1 plane 9 overwritten by the sender before this worker took them; lost");
  EXPECT_EQ(core.counters().received, 0u);
  EXPECT_EQ(core.counters().errors, 3u);
  EXPECT_EQ(core.counters().lost, 3u);
  EXPECT_NE(core.counters().last_error.find("sweep 1 plane 9"), std::string::npos);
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

namespace focusdepth {
namespace {

FocusSetup setup_of(const std::string& deployment) {
  YamlSection root = YamlSection::from_string(deployment, "deploy.yaml");
  return FocusSetup::from_deployment(root);
}

// focus.first_level: auto follows the deployment's sweep, as the tools choose for theirs (sweep_focus_level.hpp).
TEST(FocusSetup, AutoFirstLevelFollowsTheDeploymentsSweep) {
  const FocusSetup sparse = setup_of("focus: {first_level: auto}\nsweep: {plan: depth_of_field, subsample: 10}\n");
  EXPECT_EQ(sparse.params.first_level, 3);
  EXPECT_EQ(sparse.params.window, 32);  // none given: the smallest levels 3-4 take
  EXPECT_FALSE(sparse.params.first_level_auto);
  EXPECT_NE(sparse.why.find("10 planes"), std::string::npos) << sparse.why;
  EXPECT_NO_THROW(make_focus_measure(sparse.params));

  const FocusSetup dense = setup_of("focus: {first_level: auto}\nsweep: {plan: depth_of_field, subsample: 30}\n");
  EXPECT_EQ(dense.params.first_level, 1);
  EXPECT_EQ(dense.params.window, FocusMeasureParams{}.window);

  const FocusSetup given = setup_of("focus: {first_level: auto, window: 48}\nsweep: {subsample: 10}\n");
  EXPECT_EQ(given.params.window, 48);

  // Continuous mode sweeps the frames it gets, not the plan's planes.
  const FocusSetup continuous =
      setup_of("focus: {first_level: auto}\nacquisition: {mode: continuous}\nsweep: {subsample: 10}\n");
  EXPECT_EQ(continuous.params.first_level, 1);
  EXPECT_NE(continuous.why.find("continuous"), std::string::npos);
}

TEST(FocusSetup, WithoutAutoTheBlockIsTakenAsItIs) {
  const FocusSetup s = setup_of("focus: {first_level: 2, window: 16}\nsweep: {subsample: 10}\n");
  EXPECT_EQ(s.params.first_level, 2);
  EXPECT_EQ(s.params.window, 16);
  EXPECT_TRUE(s.why.empty());
  EXPECT_EQ(setup_of("sweep: {subsample: 10}\n").params.first_level, 1);  // no focus block: level 1
}

TEST(FocusSetup, AGivenWindowTooSmallForTheChosenLevelsIsAnErrorNamingIt) {
  try {
    setup_of("focus: {first_level: auto, window: 24}\nsweep: {subsample: 10}\n");
    ADD_FAILURE() << "a 24 px window for levels 3-4 was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("deploy.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("focus.window"), std::string::npos) << m;
    EXPECT_NE(m.find("32"), std::string::npos) << m;
  }
  // auto is for vwc, and a measure is never made from an unresolved auto.
  EXPECT_THROW(setup_of("focus: {measure: teng, first_level: auto}\n"), ConfigError);
  FocusMeasureParams unresolved;
  unresolved.first_level_auto = true;
  EXPECT_THROW(make_focus_measure(unresolved), ConfigError);
}

}  // namespace
}  // namespace focusdepth
