#pragma once
// Which transport a `device:` setting means, and finding a lens when it says `auto`:
//   "/dev/ttyACM0", "/dev/serial/by-id/...", any path   → SerialTransport on that path
//   "usb" / "usb:SERIAL"                                → UsbTransport (the first Lens Driver / that serial number)
//   "auto"                                              → the first lens found: serial ports first (the stable
//                                                         /dev/serial/by-id/*Optotune* names, then /dev/ttyACM*
//                                                         that sysfs says are 03eb:2018 or cannot tell), then USB
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lens/lens_transport.hpp"

namespace focusdepth {

struct LensSearchPaths {
  std::filesystem::path dev = "/dev";        // holds serial/by-id/ and ttyACM*
  std::filesystem::path sys_tty = "/sys/class/tty";
  bool usb = true;                           // also look on the USB bus (libusb)
};

// Serial devices that may be a Lens Driver, in the order `auto` tries them (by-id names sorted, then ttyACM*
// sorted; a ttyACM that is the target of a by-id link already listed is not listed twice).
std::vector<std::string> find_serial_lens_candidates(const LensSearchPaths& paths = {});

// Opens the transport a `device:` value names. Throws LensError(not_connected) naming the device (for `auto`:
// every place looked and why each failed).
std::unique_ptr<LensTransport> open_lens_transport(const std::string& device, const LensSearchPaths& paths = {});

}  // namespace focusdepth
