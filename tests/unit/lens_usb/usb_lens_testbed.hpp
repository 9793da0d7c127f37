#pragma once
// A Lens Driver 4 on an emulated USB bus, for UsbTransport tests: umockdev's testbed describes the device in sysfs
// (03eb:2018, a CDC-ACM function: interface 0 control with an interrupt endpoint, interface 1 data with bulk
// endpoints 0x02 OUT / 0x81 IN) and an ioctl handler answers libusb's usbdevfs calls. Bulk OUT bytes go to an
// EmulatedLens, its replies complete the pending bulk IN transfers; control requests (string descriptors,
// SET_LINE_CODING, SET_CONTROL_LINE_STATE) and the kernel-driver calls are recorded for the tests to check.
// The test binary must run under umockdev's preload library (main.cpp re-executes itself through umockdev-wrapper).
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "lens/emulated_lens.hpp"

namespace focusdepth {

struct UsbLensTestbedRecord {
  std::vector<std::uint8_t> bulk_out;       // every byte the host wrote to endpoint 0x02, in order
  std::vector<std::uint8_t> line_coding;    // the last SET_LINE_CODING payload (7 bytes)
  int line_coding_interface = -1;           // wIndex of that request
  int control_line_state = -1;              // wValue of the last SET_CONTROL_LINE_STATE
  std::vector<int> detached, claimed, released, attached;  // interface numbers, in call order
  int discarded_urbs = 0;                   // transfers the host cancelled (its timeouts)
};

class UsbLensTestbed {
 public:
  // `serial` is the USB iSerialNumber string; `bus`/`address` name /dev/bus/usb/BBB/AAA.
  explicit UsbLensTestbed(EmulatedLensConfig lens = {}, std::string serial = "OPT12345", int address = 4);
  ~UsbLensTestbed();
  UsbLensTestbed(const UsbLensTestbed&) = delete;
  UsbLensTestbed& operator=(const UsbLensTestbed&) = delete;

  // The cable is pulled: every usbdevfs call fails with ENODEV from now on and the device leaves sysfs.
  void unplug();
  // The cable goes back in: the device reappears (cdc_acm bound again, nothing in flight), the lens model keeps its
  // state like a lens whose driver board was only disconnected from the host.
  void replug();
  void set_silent(bool silent);  // the lens stops answering (the USB link stays up)

  UsbLensTestbedRecord record() const;
  double applied_power_dpt() const;

  struct Impl;  // the GObject/umockdev side (usb_lens_testbed.cpp)

 private:
  void plug();  // adds the device description and attaches the ioctl handler
  std::unique_ptr<Impl> impl_;
};

}  // namespace focusdepth
