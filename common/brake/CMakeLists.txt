fd_library(brake
  SOURCES brake_params.cpp obstacle_finder.cpp stopping_model.cpp brake_decision.cpp depth_watchdog.cpp
  DEPS focusdepth_config opencv_core)
