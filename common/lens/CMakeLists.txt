# focusdepth_lens: the Optotune Lens Driver 4 protocol, transports, the session driver and a device model.
# Pure C++ (POSIX termios for the serial port), no DDS.
fd_library(lens SOURCES crc16.cpp emulated_lens.cpp emulated_lens_transport.cpp lens_driver.cpp lens_protocol.cpp serial_transport.cpp
           DEPS focusdepth_config)
