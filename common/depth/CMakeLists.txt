# focusdepth_depth: the depth estimators, one folder each (heisenberg/, gauss/, model/: the method names of
# depth_method.hpp), and at the top what they share (DepthMap, thresholds, plane distances, DepthEstimator).
fd_library(depth
  SOURCES depth_threshold.cpp depth_filter.cpp depth_estimator.cpp focus_breathing.cpp sweep_focus_level.cpp plane_distances.cpp confidence_calibration.cpp
          heisenberg/heisenberg_accumulator.cpp gauss/gauss_accumulator.cpp
          model/blur_profile.cpp model/focus_curve_model.cpp model/focus_response_table.cpp model/focus_curve_profile.cpp
          model/focus_curve_fitter.cpp model/model_fit_accumulator.cpp
  DEPS focusdepth_config focusdepth_optics Ceres::ceres ${OpenCV_LIBS})
