#pragma once
// The message of the InputError (or ConfigError) `f` throws, or "" when it throws none: for tests that check a
// refusal names what is wrong.
#include <functional>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace focusdepth::test
