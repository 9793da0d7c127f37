# focusdepth_lens: the Optotune Lens Driver 4 protocol, transports, the session driver and a device model.
# Pure C++ (POSIX termios for the serial port), no DDS.
fd_library(lens SOURCES crc16.cpp emulated_lens.cpp emulated_lens_optics.cpp emulated_lens_transport.cpp lens_driver.cpp lens_protocol.cpp serial_transport.cpp
           lens_session.cpp DEPS focusdepth_program)
# The libusb transport and `device: auto` discovery (found with the DDS layer's device libraries).
if(TARGET PkgConfig::LIBUSB)
  target_sources(focusdepth_lens PRIVATE usb_transport.cpp lens_discovery.cpp)
  target_link_libraries(focusdepth_lens PUBLIC PkgConfig::LIBUSB)
endif()
# The continuous (triangle) sweep's waveform model: pure, always built.
target_sources(focusdepth_lens PRIVATE triangle_sweep.cpp)
