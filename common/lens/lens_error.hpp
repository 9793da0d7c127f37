#pragma once
// What can go wrong talking to the lens. A device's reply is input like any other: LensError is an InputError,
// and its kind maps one to one to the LensStatus a service reports.
#include <string>

#include "config/config_error.hpp"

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

class LensError : public InputError {
 public:
  LensError(LensErrorKind kind, const std::string& message) : InputError(message), kind_(kind) {}
  LensErrorKind kind() const { return kind_; }

 private:
  LensErrorKind kind_;
};

}  // namespace focusdepth
