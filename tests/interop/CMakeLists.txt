# The second DDS vendor of the tests: Eclipse Cyclone DDS (Debian's cyclonedds-dev, idlc from cyclonedds-tools;
# deploy/install-deps.sh installs both). idlc makes C types from idl/focusdepth.idl and from its ROS 2-mangled copy
# (ros2_idl.py), both into the build tree, and focusdepth_cyclone_peer reads and writes focusdepth topics with them
# (tests/integration/test_interop_*.sh). Without Cyclone the peer is not built and those tests fail, saying so.
find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONE_IDLC idlc)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The .msg files of ros2/focusdepth_msgs against the IDL (no Cyclone needed): they cannot drift apart.
add_test(NAME interop.ros2_msgs_match_idl
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_ros2_msgs.py
                 ${PROJECT_SOURCE_DIR}/idl/focusdepth.idl ${PROJECT_SOURCE_DIR}/ros2/focusdepth_msgs/msg)
add_test(NAME interop.ros2_msgs_check_detects_drift
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_ros2_msgs.py --self-test
                 ${PROJECT_SOURCE_DIR}/idl/focusdepth.idl ${PROJECT_SOURCE_DIR}/ros2/focusdepth_msgs/msg)

if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "Cyclone DDS not found: focusdepth_cyclone_peer not built (run deploy/install-deps.sh)")
  return()
endif()

set(idl_file ${PROJECT_SOURCE_DIR}/idl/focusdepth.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(ros2_idl ${gen_dir}/focusdepth_ros2.idl)
set(compat_idl ${PROJECT_SOURCE_DIR}/idl/ros2_compat/sensor_msgs.idl)
set(gen_sources ${gen_dir}/focusdepth.c ${gen_dir}/focusdepth_ros2.c ${gen_dir}/sensor_msgs.c)
add_custom_command(
  OUTPUT ${gen_dir}/focusdepth.c ${gen_dir}/focusdepth.h ${gen_dir}/focusdepth_ros2.c ${gen_dir}/focusdepth_ros2.h
         ${gen_dir}/sensor_msgs.c ${gen_dir}/sensor_msgs.h ${ros2_idl}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/ros2_idl.py ${idl_file} ${ros2_idl}
  COMMAND ${CMAKE_COMMAND} -E chdir ${gen_dir} ${CYCLONE_IDLC} -l c -Wno-implicit-extensibility ${idl_file}
  COMMAND ${CMAKE_COMMAND} -E chdir ${gen_dir} ${CYCLONE_IDLC} -l c -Wno-implicit-extensibility ${ros2_idl}
  COMMAND ${CMAKE_COMMAND} -E chdir ${gen_dir} ${CYCLONE_IDLC} -l c -Wno-implicit-extensibility ${compat_idl}
  DEPENDS ${idl_file} ${compat_idl} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_idl.py
  COMMENT "idlc focusdepth.idl, its ROS 2-mangled copy, ros2_compat/sensor_msgs.idl"
  VERBATIM)

add_executable(focusdepth_cyclone_peer cyclone_peer.c ${gen_sources})
target_include_directories(focusdepth_cyclone_peer PRIVATE ${gen_dir})
target_compile_options(focusdepth_cyclone_peer PRIVATE -Wall -Wextra)
set_source_files_properties(${gen_sources} PROPERTIES COMPILE_OPTIONS -w)
target_link_libraries(focusdepth_cyclone_peer PRIVATE CycloneDDS::ddsc m)
