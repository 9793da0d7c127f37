#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "brake_monitor/brake_monitor_core.hpp"
#include "config/config_error.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;
using Clock = BrakeMonitorCore::Clock;

namespace {

constexpr std::uint64_t kEpochNs = 1'700'000'000'000'000'000ull;  // the system clock at t0

// Both clocks `d` after t0.
Instant at(Clock::duration d) {
  return {Clock::time_point{} + d, kEpochNs + static_cast<std::uint64_t>(std::chrono::nanoseconds(d).count())};
}

VehicleStateInput speed(double v, Instant stamped) { return {stamped.system_ns, v, 0.0}; }

BrakeMonitorConfig config() {
  BrakeMonitorConfig c;
  c.depth_deadline_s = 0.5;
  c.startup_grace_s = 2.0;
  c.vehicle_timeout_s = 1.0;
  c.max_capture_age_s = 1.0;
  c.blind_timeout_s = 1.0;
  c.brake.obstacle.roi = {0.0, 0.0, 1.0, 1.0};
  c.brake.obstacle.min_pixels = 10;
  c.brake.stopping = {0.5, 5.0, 1.0, 1.0};
  return c;
}

// A map of one depth everywhere, made at `made` from frames captured `latency_s` before.
DepthMapInput map_at(float distance_m, Instant made, bool complete = true, double latency_s = 0.1) {
  DepthMapInput m;
  m.sweep_id = 3;
  m.stamp_ns = made.system_ns;
  m.depth = cv::Mat(20, 20, CV_32F, cv::Scalar(distance_m));
  m.confidence = cv::Mat(20, 20, CV_32F, cv::Scalar(1.0f));
  m.metric = true;
  m.complete = complete;
  m.frames_used = complete ? 30 : 25;
  m.frames_expected = 30;
  for (std::uint32_t p = 26; !complete && p <= 30; ++p) m.missing_planes.push_back(p);
  m.coverage = 1.0;
  m.latency_s = latency_s;
  return m;
}
const float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

TEST(BrakeMonitorCore, DecidesFromMapAndSpeed) {
  BrakeMonitorCore core(config(), at(0ms));
  EXPECT_EQ(core.state(), BrakeState::fault);  // nothing known yet
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  // v = 4: stop 4.6 m, warn 8.6 m.
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(10ms)), at(10ms)).state, BrakeState::clear);
  EXPECT_EQ(core.on_depth_map(map_at(kInf, at(15ms)), at(15ms)).state, BrakeState::clear);  // beyond the sweep
  EXPECT_EQ(core.on_depth_map(map_at(7.0f, at(20ms)), at(20ms)).state, BrakeState::warn);
  const BrakeVerdict v = core.on_depth_map(map_at(4.0f, at(30ms)), at(30ms));
  EXPECT_EQ(v.state, BrakeState::brake);
  EXPECT_DOUBLE_EQ(v.ttc_s, 1.0);
  EXPECT_EQ(core.state(), BrakeState::brake);
}

TEST(BrakeMonitorCore, FaultAtDeadlineFromTimerThenRecovers) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  core.on_depth_map(map_at(20.0f, at(100ms)), at(100ms));
  core.on_vehicle_state(speed(4.0, at(500ms)), at(500ms));
  EXPECT_FALSE(core.on_timer(at(550ms)).has_value());
  EXPECT_FALSE(core.on_timer(at(600ms)).has_value());  // exactly at the deadline: still fresh
  const auto fault = core.on_timer(at(601ms));         // the first check past it
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->state, BrakeState::fault);
  EXPECT_NE(fault->reason.find("no DepthMap within 0.5 s"), std::string::npos) << fault->reason;
  EXPECT_FALSE(core.on_timer(at(700ms)).has_value());  // not re-sent every tick
  EXPECT_TRUE(core.on_timer(at(1102ms)).has_value());  // but once per deadline period while stale
  core.on_vehicle_state(speed(4.0, at(1150ms)), at(1150ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(1200ms)), at(1200ms)).state, BrakeState::clear);  // maps are back
  EXPECT_FALSE(core.on_timer(at(1300ms)).has_value());
  EXPECT_EQ(core.faults(), 2u);
}

TEST(BrakeMonitorCore, StartupGraceBeforeFirstMap) {
  BrakeMonitorCore core(config(), at(0ms));
  EXPECT_FALSE(core.on_timer(at(1900ms)).has_value());
  const auto fault = core.on_timer(at(2100ms));
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->reason.find("first DepthMap"), std::string::npos) << fault->reason;
}

TEST(BrakeMonitorCore, StaleOrMissingSpeedIsFault) {
  BrakeMonitorCore core(config(), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(0ms)), at(0ms)).state, BrakeState::fault);  // never had a speed
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(900ms)), at(900ms)).state, BrakeState::clear);
  const BrakeVerdict v = core.on_depth_map(map_at(20.0f, at(1100ms)), at(1100ms));
  EXPECT_EQ(v.state, BrakeState::fault);
  EXPECT_NE(v.reason.find("VehicleState"), std::string::npos);
}

TEST(BrakeMonitorCore, VehicleTimeoutFaultsFromTheTimer) {
  BrakeMonitorConfig c = config();
  c.depth_deadline_s = 5.0;  // depth stays fresh: only the vehicle goes silent
  BrakeMonitorCore core(c, at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(100ms)), at(100ms)).state, BrakeState::clear);
  EXPECT_FALSE(core.on_timer(at(1000ms)).has_value());
  const auto fault = core.on_timer(at(1001ms));  // no map needed to notice
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->reason.find("no VehicleState within 1 s"), std::string::npos) << fault->reason;
  // A state that arrives already 0.8 s old is valid for only 0.2 s more: its stamp's age counts, not its arrival.
  core.on_vehicle_state(speed(4.0, at(1200ms)), at(2000ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(2100ms)), at(2100ms)).state, BrakeState::clear);
  EXPECT_FALSE(core.on_timer(at(2150ms)).has_value());
  EXPECT_TRUE(core.on_timer(at(2201ms)).has_value());
}

TEST(BrakeMonitorCore, ImplausibleOrOldVehicleStateIsFaultAndCounted) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(10ms)), at(10ms)).state, BrakeState::clear);
  for (double bad : {300.0, -20.0, 1e300, std::nan("")}) {
    const auto f = core.on_vehicle_state(speed(bad, at(20ms)), at(20ms));
    EXPECT_EQ(core.state(), BrakeState::fault) << bad;
    // The speed is unknown now: a map cannot be judged, whatever it shows.
    EXPECT_EQ(core.on_depth_map(map_at(3.0f, at(30ms)), at(30ms)).state, BrakeState::fault) << bad;
    core.on_vehicle_state(speed(4.0, at(40ms)), at(40ms));  // a good one brings it back
    EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(50ms)), at(50ms)).state, BrakeState::clear) << bad;
    if (bad == 300.0) {
      ASSERT_TRUE(f.has_value());
      EXPECT_NE(f->reason.find("speed 300 m/s outside [-15, 70]"), std::string::npos) << f->reason;
    }
  }
  VehicleStateInput jerk = speed(4.0, at(60ms));
  jerk.accel_mps2 = 50.0;
  ASSERT_TRUE(core.on_vehicle_state(jerk, at(60ms)).has_value());
  EXPECT_FALSE(core.on_vehicle_state(jerk, at(70ms)).has_value());  // said once; the timer repeats it
  EXPECT_TRUE(core.on_timer(at(561ms)).has_value());
  core.on_vehicle_state(speed(4.0, at(1400ms)), at(1400ms));
  EXPECT_TRUE(core.on_vehicle_state(speed(4.0, at(0ms)), at(1500ms)).has_value());  // stamped 1.5 s ago
  core.on_vehicle_state(speed(4.0, at(1500ms)), at(1500ms));
  EXPECT_TRUE(core.on_vehicle_state(speed(4.0, at(2000ms)), at(1500ms)).has_value());  // from the future
  EXPECT_EQ(core.counters().vehicle_rejected, 8u);
}

TEST(BrakeMonitorCore, MapsJudgedByCaptureTime) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(5000ms)), at(5000ms));
  // Arrives now, made now, but from frames taken 5 s ago: stale.
  const BrakeVerdict old = core.on_depth_map(map_at(20.0f, at(5000ms), true, 5.0), at(5000ms));
  EXPECT_EQ(old.state, BrakeState::fault);
  EXPECT_NE(old.reason.find("captured 5 s ago"), std::string::npos) << old.reason;
  // Made 0.9 s ago from frames 0.2 s older than that: 1.1 s.
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(4100ms), true, 0.2), at(5000ms)).state, BrakeState::fault);
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(4300ms), true, 0.2), at(5000ms)).state, BrakeState::clear);
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(5500ms)), at(5000ms)).state, BrakeState::fault);  // future
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(5000ms), true, 1e300), at(5000ms)).state, BrakeState::fault);
  EXPECT_EQ(core.counters().maps_stale, 4u);
}

TEST(BrakeMonitorCore, UnusableMapsAreFaultAndDoNotRearmTheDeadline) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  core.on_depth_map(map_at(20.0f, at(0ms)), at(0ms));
  DepthMapInput index_units = map_at(20.0f, at(400ms));
  index_units.metric = false;
  EXPECT_EQ(core.on_depth_map(index_units, at(400ms)).state, BrakeState::fault);
  DepthMapInput empty = map_at(20.0f, at(450ms));
  empty.frames_used = 0;
  empty.depth = cv::Mat();
  EXPECT_EQ(core.on_depth_map(empty, at(450ms)).state, BrakeState::fault);
  DepthMapInput few = map_at(20.0f, at(460ms), false);
  few.frames_used = 10;  // of 30, below min_frames_fraction 0.75
  few.missing_planes.clear();
  for (std::uint32_t p = 11; p <= 30; ++p) few.missing_planes.push_back(p);
  const BrakeVerdict f = core.on_depth_map(few, at(460ms));
  EXPECT_EQ(f.state, BrakeState::fault);
  EXPECT_NE(f.reason.find("10 of 30 planes"), std::string::npos) << f.reason;
  DepthMapInput liar = map_at(20.0f, at(470ms));  // complete, yet planes missing
  liar.missing_planes = {4};
  EXPECT_NE(core.on_depth_map(liar, at(470ms)).reason.find("inconsistent"), std::string::npos);
  DepthMapInput liar2 = map_at(20.0f, at(480ms), false);  // incomplete, yet nothing missing
  liar2.missing_planes.clear();
  liar2.frames_used = 30;
  EXPECT_EQ(core.on_depth_map(liar2, at(480ms)).state, BrakeState::fault);
  EXPECT_TRUE(core.on_timer(at(501ms)).has_value());  // the last usable map was at t0
  EXPECT_EQ(core.counters().maps_stale, 5u);
}

TEST(BrakeMonitorCore, IncompleteMapNeverClears) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(0ms), false), at(0ms)).state, BrakeState::warn);
  EXPECT_EQ(core.on_depth_map(map_at(3.0f, at(0ms), false), at(0ms)).state, BrakeState::brake);
}

TEST(BrakeMonitorCore, BlindIsWarnThenFaultNeverClear) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  // e.g. an obstacle nearer than the near plane, a blind lens: no depth anywhere, nothing seen free.
  const BrakeVerdict first = core.on_depth_map(map_at(kNaN, at(0ms)), at(0ms));
  EXPECT_EQ(first.state, BrakeState::warn);
  EXPECT_NE(first.reason.find("blind: 0 % of ROI observed free"), std::string::npos) << first.reason;
  core.on_vehicle_state(speed(4.0, at(400ms)), at(400ms));
  EXPECT_EQ(core.on_depth_map(map_at(kNaN, at(400ms)), at(400ms)).state, BrakeState::warn);
  core.on_vehicle_state(speed(4.0, at(800ms)), at(800ms));
  EXPECT_EQ(core.on_depth_map(map_at(-1.0f, at(800ms)), at(800ms)).state, BrakeState::warn);  // nonsense = unknown
  EXPECT_FALSE(core.on_timer(at(999ms)).has_value());
  const auto fault = core.on_timer(at(1000ms));  // 1 s of continuous blindness, no map needed
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->reason.find("blind for 1 s"), std::string::npos) << fault->reason;
  core.on_vehicle_state(speed(4.0, at(1100ms)), at(1100ms));
  EXPECT_EQ(core.on_depth_map(map_at(kNaN, at(1100ms)), at(1100ms)).state, BrakeState::fault);  // still blind
  EXPECT_EQ(core.on_depth_map(map_at(kInf, at(1200ms)), at(1200ms)).state, BrakeState::clear);  // free space seen
  EXPECT_FALSE(core.on_timer(at(1300ms)).has_value());
}

TEST(BrakeMonitorCore, BrakeHeldThroughBlindnessAndFaultUntilFreeSpaceIsSeen) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_EQ(core.on_depth_map(map_at(3.0f, at(0ms)), at(0ms)).state, BrakeState::brake);
  const BrakeVerdict held = core.on_depth_map(map_at(kNaN, at(100ms)), at(100ms));
  EXPECT_EQ(held.state, BrakeState::brake);
  EXPECT_NE(held.reason.find("held"), std::string::npos) << held.reason;
  // Depth goes missing: FAULT, and the latch survives it.
  const auto fault = core.on_timer(at(601ms));
  ASSERT_TRUE(fault.has_value());
  EXPECT_NE(fault->reason.find("BRAKE latched"), std::string::npos) << fault->reason;
  core.on_vehicle_state(speed(4.0, at(700ms)), at(700ms));
  EXPECT_EQ(core.on_depth_map(map_at(kNaN, at(700ms)), at(700ms)).state, BrakeState::brake);  // blind: still held
  core.on_vehicle_state(speed(0.0, at(750ms)), at(750ms));
  EXPECT_EQ(core.on_depth_map(map_at(kNaN, at(750ms)), at(750ms)).state, BrakeState::brake);  // standing: held too
  EXPECT_TRUE(core.brake_latched());
  EXPECT_EQ(core.on_depth_map(map_at(kInf, at(800ms)), at(800ms)).state, BrakeState::clear);  // free space seen
  EXPECT_FALSE(core.brake_latched());
}

TEST(BrakeMonitorCore, DdsEventsFaultAtOnce) {
  BrakeMonitorCore core(config(), at(0ms));
  core.on_vehicle_state(speed(4.0, at(0ms)), at(0ms));
  EXPECT_FALSE(core.on_depth_writers_alive(1, at(0ms)).has_value());
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(10ms)), at(10ms)).state, BrakeState::clear);
  const auto lost = core.on_depth_writers_alive(0, at(100ms));
  ASSERT_TRUE(lost.has_value());
  EXPECT_NE(lost->reason.find("liveliness"), std::string::npos) << lost->reason;
  EXPECT_FALSE(core.on_timer(at(150ms)).has_value());  // raised already; repeated once per period
  EXPECT_TRUE(core.on_timer(at(601ms)).has_value());
  EXPECT_FALSE(core.on_depth_writers_alive(0, at(620ms)).has_value());
  const auto missed = core.on_depth_deadline_missed(at(650ms));
  ASSERT_TRUE(missed.has_value());
  EXPECT_NE(missed->reason.find("deadline"), std::string::npos) << missed->reason;
  EXPECT_EQ(core.counters().dds_events, 2u);
  core.on_depth_writers_alive(1, at(700ms));
  core.on_vehicle_state(speed(4.0, at(700ms)), at(700ms));
  EXPECT_EQ(core.on_depth_map(map_at(20.0f, at(710ms)), at(710ms)).state, BrakeState::clear);
  EXPECT_FALSE(core.on_timer(at(720ms)).has_value());
}

TEST(BrakeMonitorCore, ProtectedSpeedFromThePlanOrTheMapsSweep) {
  BrakeMonitorConfig c = config();
  c.plan_distances_m = {0.5, 1.0, 2.0, 9.95, 10.0};  // visible to 9.95 m
  BrakeMonitorCore core(c, at(0ms));
  // stopping 0.5 v + v²/10 + 1 = 9.95 → v ≈ 7.35 m/s
  EXPECT_NEAR(core.protected_speed_mps(), 5.0 * (std::sqrt(0.25 + 2 * 8.95 / 5.0) - 0.5), 1e-9);
  core.on_vehicle_state(speed(8.0, at(0ms)), at(0ms));
  const BrakeVerdict fast = core.on_depth_map(map_at(kInf, at(0ms)), at(0ms));
  EXPECT_EQ(fast.state, BrakeState::warn);
  EXPECT_NE(fast.reason.find("speed above protected range"), std::string::npos) << fast.reason;
  core.on_sweep_info(3, {0.5, 15.0, 20.0});  // this map's own sweep sees farther
  EXPECT_EQ(core.on_depth_map(map_at(kInf, at(10ms)), at(10ms)).state, BrakeState::clear);
}

TEST(BrakeMonitorCore, ConfigAndDescription) {
  auto s = YamlSection::from_string(
      "depth_deadline_s: 0.8\nmin_pixels: 20\nmargin_m: 2\nmin_observed_fraction: 0.6\nmax_capture_age_s: 0.5\n"
      "max_speed_mps: 40\n",
      "l.yaml");
  const BrakeMonitorConfig c = BrakeMonitorConfig::from_yaml(s);
  EXPECT_DOUBLE_EQ(c.depth_deadline_s, 0.8);
  EXPECT_EQ(c.brake.obstacle.min_pixels, 20);
  EXPECT_DOUBLE_EQ(c.brake.stopping.margin_m, 2.0);
  EXPECT_DOUBLE_EQ(c.brake.obstacle.min_observed_fraction, 0.6);
  EXPECT_DOUBLE_EQ(c.max_capture_age_s, 0.5);
  EXPECT_DOUBLE_EQ(c.max_speed_mps, 40.0);
  auto unknown = YamlSection::from_string("deadline: 1\n", "l.yaml");
  EXPECT_THROW(BrakeMonitorConfig::from_yaml(unknown), ConfigError);
  auto period = YamlSection::from_string("depth_deadline_s: 0.1\ncheck_period_s: 0.2\n", "l.yaml");
  EXPECT_THROW(BrakeMonitorConfig::from_yaml(period), ConfigError);
  auto deployment = YamlSection::from_string(
      "brake_monitor: {max_range_m: 9.5}\nsweep: {plan: uniform_distance, near_m: 0.5, far_m: 10.0, step_m: 0.05}\n",
      "d.yaml");
  const BrakeMonitorConfig d = BrakeMonitorConfig::from_deployment(deployment);
  ASSERT_EQ(d.plan_distances_m.size(), 191u);
  EXPECT_NEAR(d.plan_distances_m.back(), 10.0, 1e-9);

  BrakeVerdict v;
  v.state = BrakeState::brake;
  v.reason = "close";
  v.distance_m = 4.234;
  v.ttc_s = 1.05;
  v.observed_free = 0.8;
  DepthMapInput m = map_at(4.0f, at(0ms), false);
  m.frames_used = 20;
  m.latency_s = 0.0451;
  m.coverage = 0.62;
  const std::string line = describe_decision(m, v);
  EXPECT_NE(line.find("sweep 3"), std::string::npos) << line;
  EXPECT_NE(line.find("frames 20/30 INCOMPLETE"), std::string::npos) << line;
  EXPECT_NE(line.find("latency 45.1 ms"), std::string::npos) << line;
  EXPECT_NE(line.find("coverage 62.0%"), std::string::npos) << line;
  EXPECT_NE(line.find("free 80%"), std::string::npos) << line;
  EXPECT_NE(line.find("nearest 4.23 m"), std::string::npos) << line;
  EXPECT_NE(line.find("BRAKE"), std::string::npos) << line;
}
