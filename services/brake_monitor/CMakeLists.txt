# Pure core (decision per depth map, depth deadline), unit-tested without DDS (tests/unit/brake_monitor);
# then the DDS node and its main.
fd_library(brake_monitor SOURCES brake_monitor_core.cpp DEPS focusdepth_brake focusdepth_config)
target_include_directories(focusdepth_brake_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET focusdepth_dds)
  fd_executable(brake_monitor SOURCES main.cpp brake_monitor_node.cpp DEPS focusdepth_brake_monitor focusdepth_dds)
endif()
