# acquisition: the pure cores, stepped and continuous (focusdepth_acquisition, unit-tested with plain data), and
# the service that runs them against the camera and DDS.
fd_library(acquisition SOURCES acquisition_params.cpp acquisition_core.cpp ramp_sweeper.cpp continuous_link.cpp
           continuous_acquisition_core.cpp
           DEPS focusdepth_optics focusdepth_config focusdepth_lens focusdepth_workers)
target_include_directories(focusdepth_acquisition PUBLIC ${PROJECT_SOURCE_DIR}/services)
# The received LensState → the cores' types (the node and tests/fuzz use it).
fd_library(acquisition_inputs SOURCES acquisition_inputs.cpp DEPS focusdepth_acquisition focusdepth_idl)
fd_executable(acquisition SOURCES main.cpp acquisition_config.cpp acquisition_node.cpp acquisition_continuous.cpp
              DEPS focusdepth_acquisition focusdepth_acquisition_inputs focusdepth_camera focusdepth_camera_msg
                   focusdepth_dds)
