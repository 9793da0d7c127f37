// Every topic is named once, with the type fastddsgen generates for it and QoS that can work.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <tuple>

#include "dds/qos.hpp"
#include "dds/topic_traits.hpp"
#include "dds/topics.hpp"

namespace focusdepth {
namespace {

TEST(Topics, NamesAndTypesAreUnique) {
  std::set<std::string> names, types;
  for (const TopicSpec* t : topic::kAll) {
    EXPECT_TRUE(names.insert(t->name).second) << t->name;
    EXPECT_TRUE(types.insert(t->type).second) << t->type;
  }
  EXPECT_EQ(names.size(), 10u);
}

TEST(Topics, QosIsUsable) {
  for (const TopicSpec* t : topic::kAll) {
    EXPECT_GE(t->history_depth, 1) << t->name;
    EXPECT_GE(t->extra_samples, 0) << t->name;
    EXPECT_GE(t->deadline_ms, 0) << t->name;
    EXPECT_GE(t->liveliness_lease_ms, 0) << t->name;
    // A transient-local late joiner needs a reliable writer to repair what it missed.
    if (t->durability == Durability::transient_local) {
      EXPECT_EQ(t->reliability, Reliability::reliable) << t->name;
    }
  }
}

// A reliable writer asks for acknowledgments at its spec's heartbeat period. A focus worker waits for them every
// half history of FocusMeasure, so the period bounds its rate at (history / 2) per period: well above the camera's
// 751 frames/s (a 50 ms period held a worker at 160 frames/s).
TEST(Topics, WritersHeartbeatAtTheirSpecsPeriodAndFocusMeasureKeepsUpWithTheCamera) {
  for (const TopicSpec* t : topic::kAll) {
    if (t->reliability != Reliability::reliable) continue;
    const auto period =
        writer_qos(*t, eprosima::fastdds::dds::DataWriterQos()).reliable_writer_qos().times.heartbeatPeriod;
    EXPECT_GT(t->heartbeat_ms, 0) << t->name;
    EXPECT_DOUBLE_EQ(period.seconds * 1e3 + period.nanosec * 1e-6, t->heartbeat_ms) << t->name;
  }
  const TopicSpec& fm = topic::kFocusMeasure;
  EXPECT_GE(1000.0 * (fm.history_depth / 2) / fm.heartbeat_ms, 2 * 751.0);
}

// Each message type maps to a spec whose type name is the generated one and whose keyed flag matches the IDL.
template <class Msg>
void expect_traits_consistent() {
  typename TopicTraits<Msg>::PubSubType type;
  const TopicSpec& spec = TopicTraits<Msg>::spec;
  EXPECT_STREQ(type.getName(), spec.type) << spec.name;
  EXPECT_EQ(type.m_isGetKeyDefined, spec.keyed) << spec.name;
  bool listed = false;
  for (const TopicSpec* t : topic::kAll) listed = listed || t == &spec;
  for (const TopicSpec* t : topic::local::kAll) listed = listed || t == &spec;
  EXPECT_TRUE(listed) << spec.name << " is missing from topic::kAll and topic::local::kAll";
}

TEST(Topics, EveryMessageTypeHasItsSpec) {
  std::apply([](auto... m) { (expect_traits_consistent<decltype(m)>(), ...); },
             std::tuple<msg::LensCommand, msg::LensState, msg::SweepInfo, msg::FocalFrame, msg::FocusMeasure,
                        msg::WorkerStatus, msg::DepthMap, msg::VehicleState, msg::BrakeDecision, msg::ServiceHealth,
                        msg::FocalFrameLocal, msg::LocalFrameReady>{});
}

// The zero-copy twins: apart from the interface's topics, and only the frame topic shares memory, which a loan
// needs a plain type for. No interface topic shares memory (late joiners: qos.cpp).
TEST(Topics, LocalTopicsAreApartAndTheFrameOneIsPlainWithDataSharing) {
  std::set<std::string> names;
  for (const TopicSpec* t : topic::kAll) {
    names.insert(t->name);
    EXPECT_FALSE(t->data_sharing) << t->name;
  }
  for (const TopicSpec* t : topic::local::kAll) {
    EXPECT_TRUE(names.insert(t->name).second) << t->name;
    EXPECT_EQ(std::string(t->name).rfind("focusdepth/local/", 0), 0u) << t->name;
  }
  EXPECT_TRUE(topic::local::kFocalFrame.data_sharing);
  EXPECT_FALSE(topic::local::kFrameReady.data_sharing);
  EXPECT_TRUE(msg::FocalFrameLocalPubSubType().is_plain());
  // Every frame the sequence topic can carry fits the twin's fixed array (FocalFrame's bound, focusdepth.idl).
  EXPECT_EQ(msg::FocalFrameLocal().pixels().size(), 1310720u);
}

// The heavy topics must be bounded, or data sharing between processes cannot carry them.
TEST(Topics, ImageTopicsAreBounded) {
  EXPECT_TRUE(msg::FocalFramePubSubType().is_bounded());
  EXPECT_TRUE(msg::FocusMeasurePubSubType().is_bounded());
  EXPECT_TRUE(msg::DepthMapPubSubType().is_bounded());
}

}  // namespace
}  // namespace focusdepth
