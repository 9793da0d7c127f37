# Pure core (decision per depth map, depth deadline) unit-tested without DDS (tests/unit/brake_monitor).
fd_library(brake_monitor SOURCES brake_monitor_core.cpp DEPS focusdepth_brake focusdepth_config)
target_include_directories(focusdepth_brake_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
