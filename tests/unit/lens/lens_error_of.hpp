#pragma once
// For the lens tests: run f, and give the LensError it threw as its message (and kind), "" when it threw none.
#include <functional>
#include <string>

#include "lens/lens_error.hpp"

namespace focusdepth {

inline std::string error_of(const std::function<void()>& f, LensErrorKind* kind = nullptr) {
  try {
    f();
  } catch (const LensError& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return {};
}

}  // namespace focusdepth
