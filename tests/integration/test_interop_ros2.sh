#!/usr/bin/env bash
# ROS 2 naming on the wire: the pipeline runs with FOCUSDEPTH_DDS_NAMING=ros2 (every topic rt/focusdepth/<snake_case>,
# type focusdepth::msg::dds_::<Type>_, FocalFrame still routed by the worker content filter) and the Cyclone peer
# uses those names, with types idlc made from the ROS 2-mangled IDL copy, as a ROS 2 node on rmw_cyclonedds would:
# the whole of test_interop_cyclone.sh (maps equal to Fast DDS's, decisions as brake_monitor made them, its
# VehicleState obeyed) under the ROS 2 names. Then a peer with the native names hears nothing of that pipeline.
export FD_INTEROP_NAMING=ros2 FOCUSDEPTH_DDS_NAMING=ros2
exec bash "$(dirname "$0")/test_interop_cyclone.sh" "$@"
