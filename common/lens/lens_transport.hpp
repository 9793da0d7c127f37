#pragma once
// The byte pipe to a Lens Driver: a serial port now (SerialTransport), libusb bulk endpoints later. LensDriver
// only needs these four operations, so a new transport is one class.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace focusdepth {

class LensTransport {
 public:
  virtual ~LensTransport() = default;
  // Writes every byte or throws LensError(not_connected).
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  // Reads until `out` is full or `timeout` has passed in total; returns the bytes read (short = timed out).
  // Throws LensError(not_connected) if the device went away.
  virtual std::size_t read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) = 0;
  // Drops whatever the device sent that nobody read (a late or corrupt reply), so the next exchange starts clean.
  virtual void discard_input() = 0;
  // False once the device is known to be gone (a hang-up on the port), without sending anything: lets a service
  // notice an unplugged lens between commands. Transports that cannot tell without an exchange say true.
  virtual bool link_up() const { return true; }
  // "serial /dev/ttyACM0" — for messages.
  virtual std::string describe() const = 0;
};

}  // namespace focusdepth
