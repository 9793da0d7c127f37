# The convention: a folder here is named after the library it tests.
#   tests/unit/<module>/test_<unit>.cpp → one GoogleTest binary test_<module>, linked to focusdepth_<module>, the
#   library that fd_library(<module>) makes in common/<module>/, services/<service>/ or tools/<tool>/:
#     common/<module>                        brake calibration camera config dds depth focus io lens offline optics
#                                            program sim workers
#     services/<service> (its pure core)     acquisition brake_monitor depth_fit focus_measure
#     services/… (a second library)          brake_monitor_inputs, lens_control_config
#     tools/focusdepth                       cli
#   Every test file is test_<what it tests>.cpp; helpers shared by a folder's tests have other names.
# A module folder with its own CMakeLists.txt defines its tests itself instead (dds, camera, calibration,
# focus_measure: extra links or a network namespace; lens_usb: UsbTransport against a umockdev-emulated device).
include(GoogleTest)
fd_module_binaries(test GTest::gtest GTest::gmock GTest::gtest_main)
foreach(t ${FD_MODULE_TARGETS})
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
