#include <gtest/gtest.h>

#include <cmath>

#include "brake_monitor_core.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;
using Clock = BrakeMonitorCore::Clock;

namespace {

BrakeMonitorConfig config() {
  BrakeMonitorConfig c;
  c.depth_deadline_s = 0.5;
  c.startup_grace_s = 2.0;
  c.vehicle_timeout_s = 1.0;
  c.brake.obstacle.roi = {0.0, 0.0, 1.0, 1.0};
  c.brake.obstacle.min_pixels = 10;
  c.brake.stopping = {0.5, 5.0, 1.0, 1.0};
  return c;
}

DepthMapInput map_at(float distance_m, bool complete = true) {
  DepthMapInput m;
  m.sweep_id = 3;
  m.depth = cv::Mat(20, 20, CV_32F, cv::Scalar(distance_m));
  m.confidence = cv::Mat(20, 20, CV_32F, cv::Scalar(1.0f));
  m.metric = true;
  m.complete = complete;
  m.frames_used = complete ? 30 : 20;
  m.frames_expected = 30;
  m.coverage = 1.0;
  return m;
}

}  // namespace

TEST(BrakeMonitorCore, DecidesFromMapAndSpeed) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  EXPECT_EQ(core.state(), BrakeState::fault);  // nothing known yet
  core.on_vehicle_state(4.0, t0);
  // v = 4: stop 4.6 m, warn 8.6 m.
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0 + 10ms).state, BrakeState::clear);
  EXPECT_EQ(core.on_depth_map(map_at(7.0f), t0 + 20ms).state, BrakeState::warn);
  const BrakeVerdict v = core.on_depth_map(map_at(4.0f), t0 + 30ms);
  EXPECT_EQ(v.state, BrakeState::brake);
  EXPECT_DOUBLE_EQ(v.ttc_s, 1.0);
  EXPECT_EQ(core.state(), BrakeState::brake);
}

TEST(BrakeMonitorCore, FaultAtDeadlineFromTimerThenRecovers) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  core.on_vehicle_state(4.0, t0);
  core.on_depth_map(map_at(20.0f), t0 + 100ms);
  core.on_vehicle_state(4.0, t0 + 500ms);
  EXPECT_FALSE(core.on_timer(t0 + 550ms).has_value());
  EXPECT_FALSE(core.on_timer(t0 + 600ms).has_value());  // exactly at the deadline: still fresh
  const auto fault = core.on_timer(t0 + 601ms);         // the first check past it
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->state, BrakeState::fault);
  EXPECT_NE(fault->reason.find("no DepthMap within 0.5 s"), std::string::npos) << fault->reason;
  EXPECT_FALSE(core.on_timer(t0 + 700ms).has_value());  // not re-sent every tick
  EXPECT_TRUE(core.on_timer(t0 + 1102ms).has_value());  // but once per deadline period while stale
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0 + 1200ms).state, BrakeState::clear);  // maps are back
  EXPECT_FALSE(core.on_timer(t0 + 1300ms).has_value());
  EXPECT_EQ(core.faults(), 2u);
}

TEST(BrakeMonitorCore, StartupGraceBeforeFirstMap) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  EXPECT_FALSE(core.on_timer(t0 + 1900ms).has_value());
  const auto fault = core.on_timer(t0 + 2100ms);
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->reason.find("first DepthMap"), std::string::npos) << fault->reason;
}

TEST(BrakeMonitorCore, StaleOrMissingSpeedIsFault) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0).state, BrakeState::fault);  // never had a speed
  core.on_vehicle_state(4.0, t0);
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0 + 900ms).state, BrakeState::clear);
  const BrakeVerdict v = core.on_depth_map(map_at(20.0f), t0 + 1100ms);
  EXPECT_EQ(v.state, BrakeState::fault);
  EXPECT_NE(v.reason.find("VehicleState"), std::string::npos);
  core.on_vehicle_state(std::nan(""), t0 + 1200ms);  // ignored: still stale
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0 + 1300ms).state, BrakeState::fault);
}

TEST(BrakeMonitorCore, UnusableMapsAreFaultAndDoNotRearmTheDeadline) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  core.on_vehicle_state(4.0, t0);
  core.on_depth_map(map_at(20.0f), t0);
  DepthMapInput index_units = map_at(20.0f);
  index_units.metric = false;
  EXPECT_EQ(core.on_depth_map(index_units, t0 + 400ms).state, BrakeState::fault);
  DepthMapInput empty = map_at(20.0f);
  empty.frames_used = 0;
  empty.depth = cv::Mat();
  EXPECT_EQ(core.on_depth_map(empty, t0 + 450ms).state, BrakeState::fault);
  EXPECT_TRUE(core.on_timer(t0 + 501ms).has_value());  // the last usable map was at t0
}

TEST(BrakeMonitorCore, IncompleteMapNeverClears) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  core.on_vehicle_state(4.0, t0);
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, false), t0).state, BrakeState::warn);
  EXPECT_EQ(core.on_depth_map(map_at(3.0f, false), t0).state, BrakeState::brake);
}

TEST(BrakeMonitorCore, BrakeHeldUntilFreeSpaceIsSeen) {
  const Clock::time_point t0{};
  BrakeMonitorCore core(config(), t0);
  core.on_vehicle_state(4.0, t0);
  DepthMapInput blind = map_at(20.0f);
  blind.depth.setTo(std::nanf(""));  // e.g. an obstacle nearer than the near plane: no depth anywhere
  EXPECT_EQ(core.on_depth_map(blind, t0).state, BrakeState::clear);  // nothing seen before: no reason to brake
  EXPECT_EQ(core.on_depth_map(map_at(3.0f), t0).state, BrakeState::brake);
  const BrakeVerdict held = core.on_depth_map(blind, t0);
  EXPECT_EQ(held.state, BrakeState::brake);
  EXPECT_NE(held.reason.find("held"), std::string::npos) << held.reason;
  EXPECT_EQ(core.on_depth_map(map_at(20.0f), t0).state, BrakeState::clear);  // free space seen: released
  EXPECT_EQ(core.on_depth_map(map_at(3.0f), t0).state, BrakeState::brake);
  core.on_vehicle_state(0.0, t0);
  EXPECT_EQ(core.on_depth_map(blind, t0).state, BrakeState::clear);  // standing still: nothing to hold
}

TEST(BrakeMonitorCore, ConfigAndDescription) {
  auto s = YamlSection::from_string("depth_deadline_s: 0.8\nmin_pixels: 20\nmargin_m: 2\n", "l.yaml");
  const BrakeMonitorConfig c = BrakeMonitorConfig::from_yaml(s);
  EXPECT_DOUBLE_EQ(c.depth_deadline_s, 0.8);
  EXPECT_EQ(c.brake.obstacle.min_pixels, 20);
  EXPECT_DOUBLE_EQ(c.brake.stopping.margin_m, 2.0);
  auto unknown = YamlSection::from_string("deadline: 1\n", "l.yaml");
  EXPECT_THROW(BrakeMonitorConfig::from_yaml(unknown), ConfigError);
  auto period = YamlSection::from_string("depth_deadline_s: 0.1\ncheck_period_s: 0.2\n", "l.yaml");
  EXPECT_THROW(BrakeMonitorConfig::from_yaml(period), ConfigError);

  BrakeVerdict v;
  v.state = BrakeState::brake;
  v.reason = "close";
  v.distance_m = 4.234;
  v.ttc_s = 1.05;
  DepthMapInput m = map_at(4.0f, false);
  m.latency_s = 0.0451;
  m.coverage = 0.62;
  const std::string line = describe_decision(m, v);
  EXPECT_NE(line.find("sweep 3"), std::string::npos) << line;
  EXPECT_NE(line.find("frames 20/30 INCOMPLETE"), std::string::npos) << line;
  EXPECT_NE(line.find("latency 45.1 ms"), std::string::npos) << line;
  EXPECT_NE(line.find("coverage 62.0%"), std::string::npos) << line;
  EXPECT_NE(line.find("nearest 4.23 m"), std::string::npos) << line;
  EXPECT_NE(line.find("BRAKE"), std::string::npos) << line;
}
