# test_focus_measure: the worker's pure core. test_focus_measure_node: its DDS node against a small test publisher
# of malformed frames, inside a loopback-only network namespace.
include(GoogleTest)
add_executable(test_focus_measure test_focus_measure_core.cpp)
target_compile_options(test_focus_measure PRIVATE ${FOCUSDEPTH_WARNINGS})
target_link_libraries(test_focus_measure PRIVATE focusdepth_focus_measure GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_focus_measure DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(TARGET focusdepth_focus_measure_node)
  add_executable(test_focus_measure_node test_focus_measure_node.cpp)
  target_compile_options(test_focus_measure_node PRIVATE ${FOCUSDEPTH_WARNINGS})
  target_compile_definitions(test_focus_measure_node PRIVATE FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_focus_measure_node PRIVATE focusdepth_focus_measure_node GTest::gtest GTest::gtest_main)
  set_property(TARGET test_focus_measure_node PROPERTY CROSSCOMPILING_EMULATOR
               ${PROJECT_SOURCE_DIR}/tests/integration/in_loopback_netns.sh)
  gtest_discover_tests(test_focus_measure_node DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
