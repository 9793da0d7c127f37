# tests/unit/<module>/*.cpp → one GoogleTest binary test_<module>, linked to focusdepth_<module>.
# A module folder with its own CMakeLists.txt defines its tests itself instead.
include(GoogleTest)
fd_module_binaries(test GTest::gtest GTest::gmock GTest::gtest_main)
foreach(t ${FD_MODULE_TARGETS})
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
