#pragma once
// The project's errors by whose fault they are, so that a program's exit status tells a user where to look:
// InputError — a file, a configuration, an argument or a network sample is wrong: fix the input (exit 2);
// DeviceError — a lens or camera does not answer, answers wrongly, or refuses a setting it should take: check the
// hardware and its connection (exit 3). Anything else is a failure of the run (exit 1). The drivers throw
// DeviceError and need nothing of the configuration layer for it; a service counts either and goes on.
#include <stdexcept>
#include <string>

namespace focusdepth {

// Exit statuses of every executable (each --help ends with exit_status_help()).
enum ExitStatus : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitDeviceFault = 3 };

// What a program prints for an error it cannot go on after, and exits with.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  virtual ExitStatus exit_status() const { return kExitFailure; }
};

class InputError : public Error {
 public:
  using Error::Error;
  ExitStatus exit_status() const override { return kExitBadInput; }
};

class DeviceError : public Error {
 public:
  using Error::Error;
  ExitStatus exit_status() const override { return kExitDeviceFault; }
};

// The exit status of any exception: an Error's own, else 1.
inline ExitStatus exit_status_of(const std::exception& e) {
  const auto* error = dynamic_cast<const Error*>(&e);
  return error ? error->exit_status() : kExitFailure;
}

// The lines every --help ends with.
inline std::string exit_status_help() {
  return "Exit status: 0 success, 1 failure, 2 bad input (a file, configuration, argument or sample; the message\n"
         "names it), 3 device fault (a lens or camera that does not answer or refuses; the message names it).\n";
}

}  // namespace focusdepth
