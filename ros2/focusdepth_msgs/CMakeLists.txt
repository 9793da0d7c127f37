# ROS 2 interface package of focusdepth, built by colcon in a ROS 2 workspace (never by focusdepth's own build:
# ROS 2 is not in Debian). tests/interop/check_ros2_msgs.py holds msg/*.msg to idl/focusdepth.idl.
cmake_minimum_required(VERSION 3.8)
project(focusdepth)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/LensCommand.msg"
  "msg/LensState.msg"
  "msg/SweepInfo.msg"
  "msg/FocalFrame.msg"
  "msg/FocusMeasure.msg"
  "msg/WorkerStatus.msg"
  "msg/DepthMap.msg"
  "msg/VehicleState.msg"
  "msg/BrakeDecision.msg"
  "msg/HealthCounter.msg"
  "msg/ServiceHealth.msg"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
