#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <focusdepthPubSubTypes.h>

#include "brake_monitor/brake_monitor_inputs.hpp"
#include "config/config_error.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;

namespace {

msg::DepthMap map_msg(float depth_m, std::uint32_t w = 8, std::uint32_t h = 6) {
  msg::DepthMap m;
  m.sweep_id(7);
  m.stamp_ns(1'000'000'000'000ull);
  m.width(w);
  m.height(h);
  m.metric(true);
  m.depth().assign(static_cast<std::size_t>(w) * h, depth_m);
  m.confidence().assign(static_cast<std::size_t>(w) * h, 1.0f);
  m.coverage(1.0);
  m.frames_used(30);
  m.frames_expected(30);
  m.complete(true);
  m.latency_s(0.2);
  return m;
}

// The path a fuzz target takes: CDR bytes → the generated type → the node's conversion.
template <class PubSub, class Msg>
Msg through_cdr(const Msg& in) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&in), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

}  // namespace

TEST(BrakeMonitorInputs, DepthMapFieldsAndViews) {
  const msg::DepthMap m = through_cdr<msg::DepthMapPubSubType>(map_msg(std::numeric_limits<float>::infinity()));
  const DepthMapInput in = to_depth_map_input(m);
  EXPECT_EQ(in.sweep_id, 7u);
  EXPECT_EQ(in.stamp_ns, 1'000'000'000'000ull);
  EXPECT_EQ(in.depth.size(), cv::Size(8, 6));
  EXPECT_TRUE(std::isinf(in.depth.at<float>(5, 7)));  // +inf (beyond the sweep) survives CDR
  EXPECT_EQ(in.depth.ptr<float>(0), m.depth().data());  // a view, not a copy
  EXPECT_EQ(in.confidence.size(), cv::Size(8, 6));
  EXPECT_EQ(in.frames_used, 30u);
  EXPECT_TRUE(in.complete);
  EXPECT_DOUBLE_EQ(in.latency_s, 0.2);
}

TEST(BrakeMonitorInputs, MismatchedSequencesAreOneMessage) {
  msg::DepthMap m = map_msg(3.0f);
  m.depth().pop_back();
  try {
    to_depth_map_input(m);
    FAIL() << "a short depth sequence was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep 7: DepthMap of 8x6 carries 47 depths"), std::string::npos)
        << e.what();
  }
  msg::DepthMap c = map_msg(3.0f);
  c.confidence().resize(3);
  EXPECT_THROW(to_depth_map_input(c), InputError);
  msg::DepthMap no_conf = map_msg(3.0f);
  no_conf.confidence().clear();  // allowed: all trusted
  EXPECT_TRUE(to_depth_map_input(no_conf).confidence.empty());
  // width × height beyond 32 bits must not wrap around to a match
  msg::DepthMap huge = map_msg(3.0f);
  huge.width(65536);
  huge.height(65536);
  EXPECT_THROW(to_depth_map_input(huge), InputError);
}

TEST(BrakeMonitorInputs, NonFiniteScalarsAreRefused) {
  msg::DepthMap m = map_msg(3.0f);
  m.latency_s(std::nan(""));
  try {
    to_depth_map_input(m);
    FAIL() << "NaN latency accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("latency_s"), std::string::npos) << e.what();
  }
  m = map_msg(3.0f);
  m.coverage(std::numeric_limits<double>::infinity());
  EXPECT_THROW(to_depth_map_input(m), InputError);

  msg::VehicleState v;
  v.stamp_ns(5);
  v.speed_mps(3.5);
  v.accel_mps2(-1.0);
  const VehicleStateInput ok = to_vehicle_state_input(through_cdr<msg::VehicleStatePubSubType>(v));
  EXPECT_EQ(ok.stamp_ns, 5u);
  EXPECT_DOUBLE_EQ(ok.speed_mps, 3.5);
  EXPECT_DOUBLE_EQ(ok.accel_mps2, -1.0);
  v.speed_mps(std::nan(""));
  EXPECT_THROW(to_vehicle_state_input(v), InputError);
  v.speed_mps(1.0);
  v.accel_mps2(-std::numeric_limits<double>::infinity());
  EXPECT_THROW(to_vehicle_state_input(v), InputError);
}

TEST(BrakeMonitorInputs, ConvertedSamplesReachTheCore) {
  BrakeMonitorConfig c;
  c.brake.obstacle.roi = {0.0, 0.0, 1.0, 1.0};
  c.brake.obstacle.min_pixels = 5;
  c.plan_distances_m = {0.5, 1.0, 5.0, 10.0};
  const std::uint64_t t_ns = 1'000'000'000'000ull;
  const Instant t0{BrakeMonitorCore::Clock::time_point{}, t_ns};
  BrakeMonitorCore core(c, t0);
  msg::VehicleState v;
  v.stamp_ns(t_ns);
  v.speed_mps(2.0);
  EXPECT_FALSE(core.on_vehicle_state(to_vehicle_state_input(v), t0).has_value());
  msg::DepthMap far = map_msg(std::numeric_limits<float>::infinity());
  far.stamp_ns(t_ns);
  EXPECT_EQ(core.on_depth_map(to_depth_map_input(far), t0).state, BrakeState::clear);
  msg::DepthMap near = map_msg(1.0f);
  near.stamp_ns(t_ns);
  EXPECT_EQ(core.on_depth_map(to_depth_map_input(near), t0).state, BrakeState::brake);
}
