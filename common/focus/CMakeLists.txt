fd_library(focus
  SOURCES simd_path.cpp wavelet.cpp dwt2.cpp clipped_box_sum.cpp output_grid.cpp frame_checks.cpp
          variance_of_wavelet_coefficients.cpp classic_focus_measures.cpp focus_measure.cpp
  DEPS focusdepth_config ${OpenCV_LIBS})
