#pragma once
// The Lens Driver 4 straight over libusb, for hosts without the cdc_acm driver or where the tty name is not
// stable: find VID 0x03EB / PID 0x2018 (optionally by serial number), detach the kernel's cdc_acm, claim the CDC
// interfaces, set the line coding (115200 8N1) and move the protocol bytes over the data interface's bulk
// endpoints. The same bytes as SerialTransport, so LensDriver cannot tell the two apart.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "lens/lens_transport.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace focusdepth {

// One Lens Driver seen on the bus.
struct UsbLensId {
  int bus = 0;
  int address = 0;
  std::string serial;  // the USB iSerialNumber string; empty if the device has none or it could not be read
  std::string to_string() const;  // "usb 001/004 serial ABC123"
};

class UsbTransport : public LensTransport {
 public:
  static constexpr std::uint16_t kVendorId = 0x03EB;   // Optotune Lens Driver 4 (an ATmega32U4 board)
  static constexpr std::uint16_t kProductId = 0x2018;
  static constexpr std::uint32_t kBaudRate = 115200;

  // Every Lens Driver on the bus, in libusb's enumeration order. Throws LensError(not_connected) if libusb itself
  // cannot start.
  static std::vector<UsbLensId> list();

  // Opens the first Lens Driver, or the one whose serial number is `serial`; throws LensError(not_connected)
  // naming what was looked for and why it failed (none found, busy, permission, no CDC data interface ...).
  explicit UsbTransport(const std::string& serial = {});
  ~UsbTransport() override;
  UsbTransport(const UsbTransport&) = delete;
  UsbTransport& operator=(const UsbTransport&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override;
  void discard_input() override;
  // False once a transfer met LIBUSB_ERROR_NO_DEVICE, or once the device left the bus (its sysfs entry is gone or
  // names another device; libusb's own device list follows hotplug events, which not every host delivers). Sends
  // nothing to the lens, so it is cheap enough to poll.
  bool link_up() const override;
  std::string describe() const override { return id_.to_string(); }

  const UsbLensId& id() const { return id_; }

 private:
  void claim_interfaces();
  void set_line_coding();
  void close();
  [[noreturn]] void fail(const std::string& what, int libusb_error) const;

  libusb_context* context_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  UsbLensId id_;
  mutable bool gone_ = false;  // the device was seen unplugged; a replugged one needs a new transport
  int control_interface_ = -1;  // CDC communication interface (class 0x02): takes the line-coding request
  int data_interface_ = -1;     // CDC data interface (class 0x0A): the bulk endpoints
  std::uint8_t in_endpoint_ = 0, out_endpoint_ = 0;
  int in_packet_size_ = 64;
  std::vector<int> claimed_, detached_;  // interfaces to release, and to hand back to the kernel driver on close
  std::vector<std::uint8_t> pending_;    // bytes of an IN packet beyond what the last read() wanted
};

}  // namespace focusdepth
