#pragma once
// The Lens Driver's CDC-ACM port (or the emulator's pseudo-terminal): termios raw, 115200 8N1, no flow control;
// reads are poll()-timed so a silent device costs exactly the timeout.
#include <string>

#include "lens/lens_transport.hpp"

namespace focusdepth {

class SerialTransport : public LensTransport {
 public:
  // Opens and configures `device`; throws LensError(not_connected) naming the device and the system error.
  explicit SerialTransport(const std::string& device);
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override;
  void discard_input() override;
  bool link_up() const override;  // no POLLHUP/POLLERR on the port (a pulled USB cable or a closed pty hangs up)
  std::string describe() const override { return "serial " + device_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;

  std::string device_;
  int fd_ = -1;
};

}  // namespace focusdepth
