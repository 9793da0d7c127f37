#pragma once
// What can go wrong talking to the lens: a DeviceError (exit 3), except a value the lens cannot take, which is the
// request's fault (exit 2, as bad input). Its kind maps one to one to the LensStatus a service reports.
#include <string>

#include "program/error.hpp"

namespace focusdepth {

enum class LensErrorKind {
  timeout,         // no complete reply in time (after the retries)
  bad_reply,       // wrong CRC, echo, length or terminator (after the retries)
  out_of_range,    // a value the device cannot take (e.g. focal power beyond its limits); never clamped
  temperature,     // the device reports its temperature outside the user range
  not_connected,   // no device, or the handshake failed
  device_error,    // any other status the device reports
};

const char* to_string(LensErrorKind kind);

class LensError : public DeviceError {
 public:
  LensError(LensErrorKind kind, const std::string& message) : DeviceError(message), kind_(kind) {}
  LensErrorKind kind() const { return kind_; }
  ExitStatus exit_status() const override {
    return kind_ == LensErrorKind::out_of_range ? kExitBadInput : kExitDeviceFault;
  }

 private:
  LensErrorKind kind_;
};

}  // namespace focusdepth
