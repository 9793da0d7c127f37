# Pure core (sweep bookkeeping around the depth accumulator), unit-tested without DDS (tests/unit/depth_fit);
# then the DDS node and its main.
fd_library(depth_fit SOURCES depth_fit_core.cpp DEPS focusdepth_depth focusdepth_config)
target_include_directories(focusdepth_depth_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET focusdepth_dds)
  fd_executable(depth_fit SOURCES main.cpp depth_fit_node.cpp DEPS focusdepth_depth_fit focusdepth_io focusdepth_dds)
endif()
