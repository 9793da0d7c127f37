# fake_camera: a GigE Vision camera (Aravis' fake-camera API) serving the simulator's rendering of a scene at the
# lens's current focal power; DDS for LensState in and VehicleState out. Needs the device stack.
if(NOT FOCUSDEPTH_BUILD_DDS)
  return()
endif()
fd_library(fake_camera_core SOURCES scene_camera.cpp fake_camera_options.cpp
           DEPS focusdepth_sim focusdepth_optics focusdepth_camera focusdepth_config focusdepth_lens)
target_include_directories(focusdepth_fake_camera_core PUBLIC ${PROJECT_SOURCE_DIR}/tools)  # "fake_camera/…"
fd_executable(fake_camera SOURCES main.cpp gv_camera_host.cpp fake_camera_link.cpp
              DEPS focusdepth_fake_camera_core focusdepth_dds focusdepth_io PkgConfig::ARAVIS)
fd_executable(camera_probe SOURCES camera_probe.cpp DEPS focusdepth_camera focusdepth_io)
fd_executable(frame_sink SOURCES frame_sink.cpp DEPS focusdepth_camera_msg focusdepth_dds focusdepth_io)
