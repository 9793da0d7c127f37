# Pure core (decision per depth map, deadlines, staleness), unit-tested without DDS (tests/unit/brake_monitor);
# the samples → core conversion (tests/unit/brake_monitor_inputs, and the fuzz targets); then the DDS node and main.
fd_library(brake_monitor SOURCES brake_monitor_core.cpp DEPS focusdepth_brake focusdepth_config focusdepth_optics)
target_include_directories(focusdepth_brake_monitor PUBLIC ${PROJECT_SOURCE_DIR}/services)
if(TARGET focusdepth_idl)
  fd_library(brake_monitor_inputs SOURCES brake_monitor_inputs.cpp DEPS focusdepth_brake_monitor focusdepth_idl)
endif()
if(TARGET focusdepth_dds)
  fd_executable(brake_monitor SOURCES main.cpp brake_monitor_node.cpp
                DEPS focusdepth_brake_monitor_inputs focusdepth_dds)
endif()
