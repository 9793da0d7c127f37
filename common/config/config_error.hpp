#pragma once
// The configuration layer's error. InputError (program/error.hpp) is every bad input the core meets (YAML, files,
// frames): the message names the file and the key or frame, so a tool can print it as is and exit 2, and a service
// can count and report it.
#include "program/error.hpp"

namespace focusdepth {

// A YAML configuration that is missing a key, has an unknown key, a wrong type or an out-of-range value.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace focusdepth
