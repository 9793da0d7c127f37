# test_lens_usb: UsbTransport and LensDriver over libusb against a Lens Driver emulated by umockdev (sysfs device
# description + an ioctl handler serving usbdevfs). Needs libumockdev and umockdev-wrapper; skipped without them.
pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper)
if(NOT TARGET focusdepth_lens OR NOT TARGET PkgConfig::LIBUSB OR NOT UMOCKDEV_FOUND OR NOT UMOCKDEV_WRAPPER)
  message(STATUS "test_lens_usb: skipped (needs libusb, libumockdev-dev and umockdev)")
  return()
endif()
add_executable(test_lens_usb main.cpp usb_lens_testbed.cpp test_usb_transport.cpp test_lens_discovery.cpp
                            test_lens_session_usb.cpp)
target_compile_options(test_lens_usb PRIVATE ${FOCUSDEPTH_WARNINGS})
target_link_libraries(test_lens_usb PRIVATE focusdepth_lens PkgConfig::UMOCKDEV GTest::gtest)
gtest_discover_tests(test_lens_usb DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
