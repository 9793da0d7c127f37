fd_library(calibration SOURCES optics_calibration.cpp target_sweep_renderer.cpp
  DEPS focusdepth_depth focusdepth_optics focusdepth_sim focusdepth_focus focusdepth_config Ceres::ceres ${OpenCV_LIBS})
