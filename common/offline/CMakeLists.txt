# focusdepth_offline: the offline twin of focus_measure → depth_fit for recorded or rendered sweeps (the streaming
# sweep → depth run, its frame read-ahead, its output files) and a parallel loop over independent runs; used by the
# focusdepth CLI. Pure C++, no DDS.
fd_library(offline SOURCES sweep_depth.cpp frame_read_ahead.cpp depth_outputs.cpp
  DEPS focusdepth_io focusdepth_focus focusdepth_depth focusdepth_optics focusdepth_calibration Threads::Threads
       ${OpenCV_LIBS})
