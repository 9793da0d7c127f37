#pragma once
// The names a topic of topics.hpp has on the wire. native: the table's own (focusdepth/DepthMap, type
// focusdepth::msg::DepthMap). ros2: what a ROS 2 node's rmw makes of topic /focusdepth/depth_map and message
// focusdepth_msgs-style type focusdepth/msg/DepthMap: topic rt/focusdepth/depth_map, type
// focusdepth::msg::dds_::DepthMap_, so ROS 2 tools see every topic. Derived from the spec by one rule, so the table
// stays the one place. Pure: no Fast DDS header.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dds/topics.hpp"

namespace focusdepth {

// Chosen per deployment (dds: naming) or by FOCUSDEPTH_DDS_NAMING; every participant of a system must agree.
enum class DdsNaming : std::uint8_t { native, ros2 };

struct TopicNames {
  std::string topic;  // DDS topic name
  std::string type;   // registered type name
};

TopicNames topic_names(const TopicSpec& spec, DdsNaming naming);

// "DepthMap" -> "depth_map": ROS 2's topic naming of a CamelCase type (an underscore before each capital that
// follows a lower-case letter or digit).
std::string snake_case(std::string_view camel);

// "native" | "ros2"; nullopt for anything else.
std::optional<DdsNaming> parse_dds_naming(std::string_view text);
const char* to_string(DdsNaming naming);

}  // namespace focusdepth
