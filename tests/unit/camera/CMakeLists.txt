# test_camera: the pure parts always; with the device stack also the Aravis driver (against Aravis' in-process fake
# camera) and the FocalFrame codec.
set(sources test_frame_decoder.cpp test_frame_sequence_monitor.cpp test_camera_settings.cpp test_stream_counters.cpp)
set(libs focusdepth_camera)
if(FOCUSDEPTH_BUILD_DDS)
  list(APPEND sources test_aravis_camera.cpp test_focal_frame_codec.cpp)
  list(APPEND libs focusdepth_camera_msg)
endif()
add_executable(test_camera ${sources})
target_compile_options(test_camera PRIVATE ${FOCUSDEPTH_WARNINGS})
target_link_libraries(test_camera PRIVATE ${libs} GTest::gtest GTest::gmock GTest::gtest_main)
gtest_discover_tests(test_camera DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# fake_camera's picture source and options (tools/fake_camera), with the device stack that builds it.
if(FOCUSDEPTH_BUILD_DDS)
  add_executable(test_fake_camera test_fake_camera.cpp)
  target_compile_options(test_fake_camera PRIVATE ${FOCUSDEPTH_WARNINGS})
  target_link_libraries(test_fake_camera PRIVATE focusdepth_fake_camera_core GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_fake_camera DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
