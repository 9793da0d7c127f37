# test_dds: topic specs, the worker content filter on real serialized samples, and publisher -> subscriber round
# trips. Every run (discovery included) happens inside a loopback-only network namespace.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_dds ${srcs})
target_compile_options(test_dds PRIVATE ${FOCUSDEPTH_WARNINGS})
target_compile_definitions(test_dds PRIVATE FOCUSDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_dds PRIVATE focusdepth_dds GTest::gtest GTest::gmock GTest::gtest_main)
set_property(TARGET test_dds PROPERTY CROSSCOMPILING_EMULATOR
             ${PROJECT_SOURCE_DIR}/tests/integration/in_loopback_netns.sh)
gtest_discover_tests(test_dds DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
