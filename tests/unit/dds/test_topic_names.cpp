// The ROS 2 names of every topic: derived from the one table by one rule, spelled as rosidl/rmw spell them.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dds/topic_names.hpp"
#include "dds/topics.hpp"

namespace focusdepth {
namespace {

TEST(TopicNames, NativeNamesAreTheTables) {
  for (const TopicSpec* t : topic::kAll) {
    const TopicNames n = topic_names(*t, DdsNaming::native);
    EXPECT_EQ(n.topic, t->name);
    EXPECT_EQ(n.type, t->type);
  }
}

TEST(TopicNames, Ros2NamesAreRmwsManglingOfEveryTopic) {
  EXPECT_EQ(topic_names(topic::kDepthMap, DdsNaming::ros2).topic, "rt/focusdepth/depth_map");
  EXPECT_EQ(topic_names(topic::kDepthMap, DdsNaming::ros2).type, "focusdepth::msg::dds_::DepthMap_");
  EXPECT_EQ(topic_names(topic::kBrakeDecision, DdsNaming::ros2).topic, "rt/focusdepth/brake_decision");
  EXPECT_EQ(topic_names(topic::kVehicleState, DdsNaming::ros2).type, "focusdepth::msg::dds_::VehicleState_");
  EXPECT_EQ(topic_names(topic::kServiceHealth, DdsNaming::ros2).topic, "rt/focusdepth/service_health");
  std::set<std::string> topics, types;
  for (const TopicSpec* t : topic::kAll) {
    // The rule reads the type's last component: every spec must be focusdepth::msg::<Type>, topic focusdepth/<Type>.
    const std::string type(t->type), base = type.substr(type.rfind(':') + 1);
    EXPECT_EQ(type, "focusdepth::msg::" + base);
    EXPECT_EQ(std::string(t->name), "focusdepth/" + base);
    const TopicNames n = topic_names(*t, DdsNaming::ros2);
    EXPECT_EQ(n.topic, "rt/focusdepth/" + snake_case(base));
    EXPECT_EQ(n.type, "focusdepth::msg::dds_::" + base + "_");
    EXPECT_TRUE(topics.insert(n.topic).second) << n.topic;
    EXPECT_TRUE(types.insert(n.type).second) << n.type;
  }
}

TEST(TopicNames, Ros2StandardMessagesKeepTheirNamesInEitherNaming) {
  for (const TopicSpec* t : topic::ros2_compat::kAll) {
    for (const DdsNaming naming : {DdsNaming::native, DdsNaming::ros2}) {
      EXPECT_EQ(topic_names(*t, naming).topic, t->name);
      EXPECT_EQ(topic_names(*t, naming).type, t->type);
    }
  }
  EXPECT_EQ(topic_names(topic::ros2_compat::kDepthImage, DdsNaming::ros2).topic, "rt/focusdepth/depth/image");
}

TEST(TopicNames, SnakeCaseFollowsRos2) {
  EXPECT_EQ(snake_case("DepthMap"), "depth_map");
  EXPECT_EQ(snake_case("LensCommand"), "lens_command");
  EXPECT_EQ(snake_case("Image"), "image");
  EXPECT_EQ(snake_case("Mono8Frame"), "mono8_frame");
}

TEST(TopicNames, NamingParses) {
  EXPECT_EQ(parse_dds_naming("native"), DdsNaming::native);
  EXPECT_EQ(parse_dds_naming("ros2"), DdsNaming::ros2);
  EXPECT_EQ(parse_dds_naming("ROS2"), std::nullopt);
  EXPECT_EQ(parse_dds_naming(""), std::nullopt);
  EXPECT_STREQ(to_string(DdsNaming::ros2), "ros2");
}

}  // namespace
}  // namespace focusdepth
