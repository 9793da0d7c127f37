#include <gtest/gtest.h>

#include <cmath>

#include "brake/brake_decision.hpp"
#include "brake/stopping_model.hpp"
#include "brake/sweep_range.hpp"

using namespace focusdepth;

namespace {
// An obstacle at d (150 px support) in a 1000 px ROI whose other pixels are beyond the sweep (+inf): free space.
Obstacle at(double d, int far_pixels = 850) {
  Obstacle o;
  o.found = true;
  o.distance_m = d;
  o.valid_pixels = 150;
  o.support_pixels = 150;
  o.roi_pixels = 1000;
  o.far_pixels = far_pixels;
  o.depths_m.assign(150, static_cast<float>(d));
  return o;
}
Obstacle nothing(int far_pixels) {
  Obstacle o;
  o.roi_pixels = 1000;
  o.far_pixels = far_pixels;
  return o;
}
BrakeParams params() {
  BrakeParams p;
  p.stopping = {0.5, 5.0, 1.0, 1.0};  // t_r, a, margin, warn lead
  p.obstacle.max_range_m = 20.0;
  p.obstacle.min_observed_fraction = 0.5;
  return p;
}
BrakeSituation moving(double speed, bool complete = true, double range = 20.0) { return {speed, complete, range}; }
}  // namespace

TEST(StoppingModel, ReactionPlusBrakingPlusMargin) {
  const StoppingParams s{0.5, 5.0, 1.0, 1.0};
  // 10 m/s: 5 m reaction + 100/10 = 10 m braking + 1 m margin.
  EXPECT_DOUBLE_EQ(stopping_distance_m(10.0, s), 16.0);
  EXPECT_DOUBLE_EQ(stopping_distance_m(0.0, s), 1.0);
  EXPECT_DOUBLE_EQ(stopping_distance_m(-3.0, s), 1.0);
}

TEST(StoppingModel, ProtectedSpeedInvertsStoppingDistance) {
  const StoppingParams s{0.5, 5.0, 1.0, 1.0};
  EXPECT_NEAR(protected_speed_mps(16.0, s), 10.0, 1e-9);
  EXPECT_NEAR(stopping_distance_m(protected_speed_mps(9.95, s), s), 9.95, 1e-9);
  EXPECT_DOUBLE_EQ(protected_speed_mps(0.5, s), 0.0);  // not even the margin fits
}

TEST(SweepRange, SecondFarthestPlane) {
  EXPECT_DOUBLE_EQ(sweep_visible_range_m({0.5, 1.0, 6.0, 10.0}), 6.0);
  EXPECT_DOUBLE_EQ(sweep_visible_range_m({10.0, 6.0, 1.0, 0.5}), 6.0);  // a far-to-near sweep alike
  EXPECT_TRUE(std::isnan(sweep_visible_range_m({3.0})));
}

TEST(StoppingModel, TimeToCollision) {
  EXPECT_DOUBLE_EQ(time_to_collision_s(20.0, 8.0), 2.5);
  EXPECT_TRUE(std::isinf(time_to_collision_s(20.0, 0.0)));
  EXPECT_TRUE(std::isinf(time_to_collision_s(20.0, -1.0)));
}

TEST(BrakeDecision, ThresholdsAroundStoppingAndWarningDistance) {
  const BrakeParams p = params();
  // v = 4 m/s: stop = 2 + 1.6 + 1 = 4.6 m; warn = 4.6 + 4 = 8.6 m.
  EXPECT_EQ(decide_brake(at(4.5), moving(4.0), p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(4.6), moving(4.0), p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(4.7), moving(4.0), p).state, BrakeState::warn);
  EXPECT_EQ(decide_brake(at(8.6), moving(4.0), p).state, BrakeState::warn);
  EXPECT_EQ(decide_brake(at(8.7), moving(4.0), p).state, BrakeState::clear);
  const BrakeVerdict v = decide_brake(at(6.0), moving(4.0), p);
  EXPECT_DOUBLE_EQ(v.ttc_s, 1.5);
  EXPECT_DOUBLE_EQ(v.stopping_distance_m, 4.6);
  EXPECT_DOUBLE_EQ(v.distance_m, 6.0);
  EXPECT_NE(v.reason.find("6 m"), std::string::npos) << v.reason;
}

TEST(BrakeDecision, StandingStillOnlyMarginMatters) {
  const BrakeParams p = params();
  EXPECT_EQ(decide_brake(at(0.8), moving(0.0), p).state, BrakeState::brake);
  const BrakeVerdict v = decide_brake(at(2.0), moving(0.0), p);
  EXPECT_EQ(v.state, BrakeState::clear);
  EXPECT_TRUE(std::isinf(v.ttc_s));
}

TEST(BrakeDecision, ClearNeedsObservedFreeSpace) {
  const BrakeParams p = params();
  const BrakeVerdict seen = decide_brake(nothing(600), moving(10.0), p);  // 60 % beyond the sweep
  EXPECT_EQ(seen.state, BrakeState::clear) << seen.reason;
  EXPECT_TRUE(std::isnan(seen.distance_m));
  EXPECT_DOUBLE_EQ(seen.observed_free, 0.6);
  EXPECT_TRUE(seen.free_space_seen);
  // A blind lens, a textureless wall, an obstacle nearer than the near plane: no depth is no evidence.
  const BrakeVerdict blind = decide_brake(nothing(0), moving(10.0), p);
  EXPECT_EQ(blind.state, BrakeState::warn);
  EXPECT_TRUE(blind.blind);
  EXPECT_FALSE(blind.free_space_seen);
  EXPECT_NE(blind.reason.find("blind: 0 % of ROI observed free (need 50 %)"), std::string::npos) << blind.reason;
  EXPECT_EQ(decide_brake(nothing(499), moving(10.0), p).state, BrakeState::warn);
  // Depths nearer than the warning distance are not free space, even too few to be an obstacle.
  Obstacle outliers = nothing(400);
  outliers.depths_m.assign(140, 5.0f);
  outliers.valid_pixels = 140;
  EXPECT_EQ(decide_brake(outliers, moving(4.0), p).state, BrakeState::warn);   // 5 m < warn 8.6 m: 40 % free
  EXPECT_EQ(decide_brake(outliers, moving(0.0), p).state, BrakeState::clear);  // standing: 54 % beyond 1 m
}

TEST(BrakeDecision, NoObstacleIsClearOnlyWhenMapComplete) {
  const BrakeParams p = params();
  const BrakeVerdict partial = decide_brake(nothing(900), moving(10.0, false), p);
  EXPECT_EQ(partial.state, BrakeState::warn);
  EXPECT_NE(partial.reason.find("incomplete"), std::string::npos) << partial.reason;
  EXPECT_FALSE(partial.free_space_seen);  // missing planes may hide what would hold a BRAKE
}

TEST(BrakeDecision, IncompleteMapStillBrakesButNeverClears) {
  const BrakeParams p = params();
  EXPECT_EQ(decide_brake(at(3.0), moving(4.0, false), p).state, BrakeState::brake);
  EXPECT_EQ(decide_brake(at(19.0), moving(4.0, false), p).state, BrakeState::warn);
}

TEST(BrakeDecision, AboveProtectedSpeedNeverClears) {
  const BrakeParams p = params();
  // Visible to 9.95 m: protected up to the speed whose stopping distance is 9.95 m (~5.47 m/s here).
  const double vp = protected_speed_mps(9.95, p.stopping);
  EXPECT_EQ(decide_brake(nothing(1000), moving(vp - 0.01, true, 9.95), p).state, BrakeState::clear);
  const BrakeVerdict fast = decide_brake(nothing(1000), moving(vp + 0.01, true, 9.95), p);
  EXPECT_EQ(fast.state, BrakeState::warn);
  EXPECT_FALSE(fast.free_space_seen);
  EXPECT_NE(fast.reason.find("speed above protected range"), std::string::npos) << fast.reason;
  // max_range_m bounds it too, and stands in when the sweep's range is unknown.
  BrakeParams short_range = p;
  short_range.obstacle.max_range_m = 5.0;
  EXPECT_EQ(decide_brake(nothing(1000), moving(vp - 0.01, true, 9.95), short_range).state, BrakeState::warn);
  EXPECT_EQ(decide_brake(nothing(1000), moving(vp - 0.01, true, std::nan("")), p).state, BrakeState::clear);
  // An obstacle within the stopping distance still brakes at any speed.
  EXPECT_EQ(decide_brake(at(3.0), moving(30.0, true, 9.95), p).state, BrakeState::brake);
}

TEST(BrakeDecision, NegativeSpeedByMagnitudeAndNeverClear) {
  const BrakeParams p = params();
  EXPECT_EQ(decide_brake(at(3.0), moving(-10.0), p).state, BrakeState::brake);  // a sign error must not hide it
  const BrakeVerdict reversing = decide_brake(nothing(1000), moving(-2.0), p);
  EXPECT_EQ(reversing.state, BrakeState::warn);
  EXPECT_NE(reversing.reason.find("reversing"), std::string::npos) << reversing.reason;
  EXPECT_EQ(decide_brake(nothing(1000), moving(-0.05), p).state, BrakeState::clear);  // standing, sensor noise
}

TEST(BrakeDecision, StateNames) {
  EXPECT_STREQ(to_string(BrakeState::clear), "CLEAR");
  EXPECT_STREQ(to_string(BrakeState::warn), "WARN");
  EXPECT_STREQ(to_string(BrakeState::brake), "BRAKE");
  EXPECT_STREQ(to_string(BrakeState::fault), "FAULT");
  EXPECT_EQ(fault_verdict("stale").state, BrakeState::fault);
}
