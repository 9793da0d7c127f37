<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The package is named `focusdepth` (its folder says what it is): rosidl puts the package name into the DDS type
     name, and focusdepth's ros2 naming registers focusdepth::msg::dds_::<Type>_, i.e. messages focusdepth/msg/<Type>. -->
<package format="3">
  <name>focusdepth</name>
  <version>0.1.0</version>
  <description>ROS 2 messages of focusdepth (depth from focus): the same fields, in the same order, as the structs of
    idl/focusdepth.idl, so ROS 2 nodes read and write focusdepth's DDS topics when focusdepth runs with
    dds: naming: ros2 (or FOCUSDEPTH_DDS_NAMING=ros2).</description>
  <maintainer email="focusdepth@example.invalid">focusdepth</maintainer>
  <license>see the focusdepth repository</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
