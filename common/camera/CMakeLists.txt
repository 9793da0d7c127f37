# Camera core: frame decoding/validation (no device), and, with the device stack, the Aravis camera driver and the
# FocalFrame pixel codec (focusdepth_camera_msg: the IDL's generated types only, no DDS entities).
set(camera_sources pixel_encoding.cpp frame_decoder.cpp frame_sequence_monitor.cpp camera_settings.cpp
                   stream_counters.cpp)
set(camera_deps focusdepth_config ${OpenCV_LIBS})
if(FOCUSDEPTH_BUILD_DDS)
  list(APPEND camera_sources aravis_camera.cpp)
  list(APPEND camera_deps PkgConfig::ARAVIS)
endif()
fd_library(camera SOURCES ${camera_sources} DEPS ${camera_deps})
if(FOCUSDEPTH_BUILD_DDS)
  fd_library(camera_msg SOURCES focal_frame_codec.cpp DEPS focusdepth_camera focusdepth_idl)
endif()
