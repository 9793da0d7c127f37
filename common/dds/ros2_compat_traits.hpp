#pragma once
// TopicTraits for ROS 2's standard messages (idl/ros2_compat/sensor_msgs.idl, topic::ros2_compat), so
// DdsParticipant::make_writer<sensor_msgs::msg::dds_::Image_>() works like any focusdepth topic. Link
// focusdepth_ros2_compat_idl to use it.
#include <sensor_msgsPubSubTypes.h>

#include "dds/topic_traits.hpp"

namespace focusdepth {

template <>
struct TopicTraits<sensor_msgs::msg::dds_::Image_> {
  using PubSubType = sensor_msgs::msg::dds_::Image_PubSubType;
  static constexpr const TopicSpec& spec = topic::ros2_compat::kDepthImage;
};

template <>
struct TopicTraits<sensor_msgs::msg::dds_::CameraInfo_> {
  using PubSubType = sensor_msgs::msg::dds_::CameraInfo_PubSubType;
  static constexpr const TopicSpec& spec = topic::ros2_compat::kDepthCameraInfo;
};

}  // namespace focusdepth
