fd_library(io SOURCES atomic_output.cpp mcap_writer.cpp mcap_reader.cpp frame_io.cpp image_header.cpp float_tiff.cpp depth_colormap.cpp sweep_manifest.cpp
  DEPS focusdepth_config focusdepth_optics yaml-cpp ${OpenCV_LIBS})
