# focusdepth_ros2_compat_idl: fastddsgen's types for sensor_msgs.idl (ROS 2's Image and CameraInfo on the wire),
# generated into the build tree, for `focusdepth depth-image`.
set(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/sensor_msgs.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources ${gen_dir}/sensor_msgs.cxx ${gen_dir}/sensor_msgsPubSubTypes.cxx)
set(gen_headers ${gen_dir}/sensor_msgs.h ${gen_dir}/sensor_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${idl_file} > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  DEPENDS ${idl_file}
  COMMENT "fastddsgen ros2_compat/sensor_msgs.idl"
  VERBATIM)
add_library(focusdepth_ros2_compat_idl STATIC ${gen_sources} ${gen_headers})
target_include_directories(focusdepth_ros2_compat_idl SYSTEM PUBLIC ${gen_dir})
target_compile_options(focusdepth_ros2_compat_idl PRIVATE -w)
target_link_libraries(focusdepth_ros2_compat_idl PUBLIC fastrtps fastcdr)
