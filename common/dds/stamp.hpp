#pragma once
// The stamp every sample carries: system clock, nanoseconds since the Unix epoch (comparable across hosts that
// run time synchronisation; steady clocks are not).
#include <chrono>
#include <cstdint>

namespace focusdepth {

inline std::uint64_t stamp_now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

// Seconds from stamp `from_ns` to `to_ns` (negative when `to` is earlier).
inline double stamp_seconds_between(std::uint64_t from_ns, std::uint64_t to_ns) {
  return (static_cast<double>(to_ns) - static_cast<double>(from_ns)) * 1e-9;
}

}  // namespace focusdepth
