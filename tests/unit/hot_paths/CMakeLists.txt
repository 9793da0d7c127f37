# test_hot_path_allocations: the per-frame hot paths (frame decode -> VWC focus measure; depth_fit's per-plane fold)
# allocate nothing once warm. Its own executable: it replaces malloc and operator new to count allocations, which
# would count every other test's too.
# ASan owns malloc too: a second replacement crashes at start, so a sanitized build (the asan preset) leaves it out.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  message(STATUS "test_hot_path_allocations: not built, AddressSanitizer replaces malloc itself")
  return()
endif()
include(GoogleTest)
add_executable(test_hot_path_allocations counting_allocator.cpp test_hot_path_allocations.cpp)
target_compile_options(test_hot_path_allocations PRIVATE ${FOCUSDEPTH_WARNINGS})
target_link_libraries(test_hot_path_allocations PRIVATE focusdepth_camera focusdepth_focus_measure focusdepth_depth_fit
                      GTest::gtest GTest::gtest_main)
if(TARGET focusdepth_camera_msg AND TARGET focusdepth_depth_fit_inputs)
  # The received samples too: decode_focal_frame of a FocalFrame, a FocusMeasure into a recycled PlaneMeasure.
  target_sources(test_hot_path_allocations PRIVATE test_sample_allocations.cpp)
  target_link_libraries(test_hot_path_allocations PRIVATE focusdepth_camera_msg focusdepth_depth_fit_inputs)
endif()
gtest_discover_tests(test_hot_path_allocations DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
