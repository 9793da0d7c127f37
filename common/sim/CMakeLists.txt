fd_library(sim SOURCES scene.cpp scratch_buffer.cpp sensor_noise.cpp defocus_blur.cpp defocus_psf.cpp procedural_texture.cpp sweep_renderer.cpp
  DEPS focusdepth_optics focusdepth_io focusdepth_config ${OpenCV_LIBS})
