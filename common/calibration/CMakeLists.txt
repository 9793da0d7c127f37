fd_library(calibration SOURCES optics_calibration.cpp target_sweep_renderer.cpp recorded_target_sweep.cpp
  target_cells.cpp focus_response.cpp calibration_file.cpp target_breathing.cpp
  DEPS focusdepth_depth focusdepth_io focusdepth_optics focusdepth_sim focusdepth_focus focusdepth_config Ceres::ceres ${OpenCV_LIBS})
