# lens_control: core (pure, unit-tested), node (DDS), main.
fd_library(lens_control_core SOURCES lens_control_core.cpp DEPS focusdepth_lens focusdepth_config)
fd_executable(lens_control SOURCES main.cpp lens_control_node.cpp DEPS focusdepth_lens_control_core focusdepth_dds)
target_include_directories(focusdepth_lens_control_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
