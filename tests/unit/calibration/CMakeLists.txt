# The calibration test renders target sweeps with the simulator and scores them with the focus measure.
add_executable(test_calibration test_optics_calibration.cpp test_recorded_target_sweep.cpp test_focus_response.cpp
               test_target_breathing.cpp)
target_compile_options(test_calibration PRIVATE ${FOCUSDEPTH_WARNINGS})
target_compile_definitions(test_calibration PRIVATE FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_calibration PRIVATE focusdepth_calibration focusdepth_sim focusdepth_focus focusdepth_io
                      GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_calibration DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
