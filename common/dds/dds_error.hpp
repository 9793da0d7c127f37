#pragma once
#include <stdexcept>

namespace focusdepth {

// DDS refused to make an entity (bad profile file, unknown profile, incompatible QoS...). The message names what.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace focusdepth
