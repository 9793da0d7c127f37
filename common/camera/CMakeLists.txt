# Camera core: frame decoding/validation (no device), and the Aravis camera driver (only with the device stack).
set(camera_sources pixel_encoding.cpp frame_decoder.cpp frame_sequence_monitor.cpp camera_settings.cpp)
set(camera_deps focusdepth_config ${OpenCV_LIBS})
if(FOCUSDEPTH_BUILD_DDS)
  list(APPEND camera_sources aravis_camera.cpp)
  list(APPEND camera_deps PkgConfig::ARAVIS)
endif()
fd_library(camera SOURCES ${camera_sources} DEPS ${camera_deps})
