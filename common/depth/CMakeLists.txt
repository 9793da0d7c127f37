fd_library(depth
  SOURCES depth_threshold.cpp heisenberg_accumulator.cpp confidence_calibration.cpp blur_profile.cpp focus_curve_model.cpp focus_response_table.cpp focus_curve_profile.cpp
          focus_curve_fitter.cpp model_fit_accumulator.cpp log_parabola_accumulator.cpp
          depth_estimator.cpp focus_breathing.cpp sweep_focus_level.cpp plane_distances.cpp
  DEPS focusdepth_config focusdepth_optics Ceres::ceres ${OpenCV_LIBS})
