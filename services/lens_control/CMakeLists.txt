# lens_control: its configuration (pure, unit-tested), node (DDS), main. The session logic is common/lens's
# LensSession, shared with `focusdepth lens`.
fd_library(lens_control_config SOURCES lens_control_config.cpp DEPS focusdepth_lens focusdepth_config)
fd_executable(lens_control SOURCES main.cpp lens_control_node.cpp DEPS focusdepth_lens_control_config focusdepth_dds)
target_include_directories(focusdepth_lens_control_config PUBLIC ${PROJECT_SOURCE_DIR}/services)
