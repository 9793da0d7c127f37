# Pure core (sweep bookkeeping around the depth accumulator), unit-tested without DDS (tests/unit/depth_fit).
if(TARGET focusdepth_depth)
  fd_library(depth_fit SOURCES depth_fit_core.cpp DEPS focusdepth_depth focusdepth_config)
  target_include_directories(focusdepth_depth_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()
