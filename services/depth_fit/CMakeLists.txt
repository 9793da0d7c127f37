# Pure core (sweep bookkeeping around the depth accumulator), unit-tested without DDS (tests/unit/depth_fit);
# then the DDS node and its main.
# (focusdepth_acquisition: the deployment's acquisition block, read to check the sweep timeout against it.)
fd_library(depth_fit SOURCES depth_fit_core.cpp DEPS focusdepth_depth focusdepth_config focusdepth_acquisition
           focusdepth_calibration)
target_include_directories(focusdepth_depth_fit PUBLIC ${PROJECT_SOURCE_DIR}/services)
if(TARGET focusdepth_idl)
  # The received samples → the core's types (the node and tests/fuzz use it).
  fd_library(depth_fit_inputs SOURCES depth_fit_inputs.cpp DEPS focusdepth_depth_fit focusdepth_idl)
endif()
if(TARGET focusdepth_dds)
  fd_executable(depth_fit SOURCES main.cpp depth_fit_node.cpp
                DEPS focusdepth_depth_fit focusdepth_depth_fit_inputs focusdepth_io focusdepth_dds)
endif()
