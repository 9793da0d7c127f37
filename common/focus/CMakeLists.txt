fd_library(focus
  SOURCES simd_path.cpp wavelet.cpp dwt2_passes.cpp dwt2.cpp dwt2_stream.cpp box_sum_kernels.cpp clipped_box_sum.cpp
          detail_variance_stream.cpp output_grid.cpp frame_checks.cpp
          variance_of_wavelet_coefficients.cpp classic_focus_measures.cpp focus_measure.cpp
  DEPS focusdepth_config ${OpenCV_LIBS})
