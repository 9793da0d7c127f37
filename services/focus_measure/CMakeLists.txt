# Pure core (frame → focus measure with counters), then the DDS node and its main.
fd_library(focus_measure SOURCES focus_measure_core.cpp DEPS focusdepth_focus focusdepth_config)
target_include_directories(focusdepth_focus_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET focusdepth_dds AND TARGET focusdepth_camera_msg)
  fd_executable(focus_measure SOURCES main.cpp focus_measure_node.cpp
                DEPS focusdepth_focus_measure focusdepth_camera_msg focusdepth_dds)
endif()
