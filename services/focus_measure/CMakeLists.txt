# Pure core (frame → focus measure with counters); the DDS node (a library, so tests/unit/focus_measure can drive it
# in-process); the executable.
fd_library(focus_measure SOURCES focus_measure_core.cpp
           DEPS focusdepth_focus focusdepth_config focusdepth_depth focusdepth_optics)
target_include_directories(focusdepth_focus_measure PUBLIC ${PROJECT_SOURCE_DIR}/services)
if(TARGET focusdepth_dds AND TARGET focusdepth_camera_msg)
  fd_library(focus_measure_node SOURCES focus_measure_node.cpp
             DEPS focusdepth_focus_measure focusdepth_camera_msg focusdepth_dds)
  fd_executable(focus_measure SOURCES main.cpp DEPS focusdepth_focus_measure_node)
endif()
