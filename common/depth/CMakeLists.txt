fd_library(depth SOURCES depth_threshold.cpp heisenberg_accumulator.cpp DEPS focusdepth_config ${OpenCV_LIBS})
