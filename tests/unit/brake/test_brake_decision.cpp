#include <gtest/gtest.h>

#include <cmath>

#include "brake/brake_decision.hpp"
#include "brake/stopping_model.hpp"

using namespace focusdepth;

namespace {
Obstacle at(double d) {
  Obstacle o;
  o.found = true;
  o.distance_m = d;
  o.valid_pixels = 1000;
  o.support_pixels = 150;
  return o;
}
BrakeParams params() {
  BrakeParams p;
  p.stopping = {0.5, 5.0, 1.0, 1.0};  // t_r, a, margin, warn lead
  return p;
}
}  // namespace

TEST(StoppingModel, ReactionPlusBrakingPlusMargin) {
  const StoppingParams s{0.5, 5.0, 1.0, 1.0};
  // 10 m/s: 5 m reaction + 100/10 = 10 m braking + 1 m margin.
  EXPECT_DOUBLE_EQ(stopping_distance_m(10.0, s), 16.0);
  EXPECT_DOUBLE_EQ(stopping_distance_m(0.0, s), 1.0);
  EXPECT_DOUBLE_EQ(stopping_distance_m(-3.0, s), 1.0);
}

TEST(StoppingModel, TimeToCollision) {
  EXPECT_DOUBLE_EQ(time_to_collision_s(20.0, 8.0), 2.5);
  EXPECT_TRUE(std::isinf(time_to_collision_s(20.0, 0.0)));
  EXPECT_TRUE(std::isinf(time_to_collision_s(20.0, -1.0)));
}

TEST(BrakeDecision, ThresholdsAroundStoppingAndWarningDistance) {
  const BrakeParams p = params();
  // v = 4 m/s: stop = 2 + 1.6 + 1 = 4.6 m; warn = 4.6 + 4 = 8.6 m.
  EXPECT_EQ(decide_brake(at(4.5), 4.0, true, p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(4.6), 4.0, true, p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(4.7), 4.0, true, p).state, BrakeState::warn);
  EXPECT_EQ(decide_brake(at(8.6), 4.0, true, p).state, BrakeState::warn);
  EXPECT_EQ(decide_brake(at(8.7), 4.0, true, p).state, BrakeState::clear);
  const BrakeVerdict v = decide_brake(at(6.0), 4.0, true, p);
  EXPECT_DOUBLE_EQ(v.ttc_s, 1.5);
  EXPECT_DOUBLE_EQ(v.stopping_distance_m, 4.6);
  EXPECT_DOUBLE_EQ(v.distance_m, 6.0);
  EXPECT_NE(v.reason.find("6 m"), std::string::npos) << v.reason;
}

TEST(BrakeDecision, StandingStillOnlyMarginMatters) {
  const BrakeParams p = params();
  EXPECT_EQ(decide_brake(at(0.8), 0.0, true, p).state, BrakeState::brake);
  const BrakeVerdict v = decide_brake(at(2.0), 0.0, true, p);
  EXPECT_EQ(v.state, BrakeState::clear);
  EXPECT_TRUE(std::isinf(v.ttc_s));
}

TEST(BrakeDecision, NoObstacleIsClearOnlyWhenMapComplete) {
  const BrakeParams p = params();
  Obstacle none;
  none.valid_pixels = 12;
  const BrakeVerdict full = decide_brake(none, 10.0, true, p);
  EXPECT_EQ(full.state, BrakeState::clear);
  EXPECT_TRUE(std::isnan(full.distance_m));
  const BrakeVerdict partial = decide_brake(none, 10.0, false, p);
  EXPECT_EQ(partial.state, BrakeState::warn);
  EXPECT_NE(partial.reason.find("incomplete"), std::string::npos) << partial.reason;
}

TEST(BrakeDecision, IncompleteMapStillBrakesButNeverClears) {
  const BrakeParams p = params();
  EXPECT_EQ(decide_brake(at(3.0), 4.0, false, p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(50.0), 4.0, false, p).state, BrakeState::warn);
}

TEST(BrakeDecision, StateNames) {
  EXPECT_STREQ(to_string(BrakeState::clear), "CLEAR");
  EXPECT_STREQ(to_string(BrakeState::warn), "WARN");
  EXPECT_STREQ(to_string(BrakeState::brake), "BRAKE");
  EXPECT_STREQ(to_string(BrakeState::fault), "FAULT");
  EXPECT_EQ(fault_verdict("stale").state, BrakeState::fault);
}
