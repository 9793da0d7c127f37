#pragma once
// Is depth fresh? A deadline on DepthMap arrival, checked by the caller's timer with an injected clock, so FAULT is
// raised when the deadline passes — not when (or if) the next sample comes.
#include <chrono>

namespace focusdepth {

class DepthWatchdog {
 public:
  using Clock = std::chrono::steady_clock;
  // The first map is due `startup_grace` after `start`; later maps within `deadline` of the previous one.
  DepthWatchdog(Clock::duration deadline, Clock::duration startup_grace, Clock::time_point start);

  void on_map(Clock::time_point now);
  bool expired(Clock::time_point now) const { return now > due_; }
  Clock::time_point due() const { return due_; }
  bool ever_received() const { return received_; }
  Clock::duration deadline() const { return deadline_; }
  Clock::time_point startup_end() const { return startup_end_; }

 private:
  Clock::duration deadline_;
  Clock::time_point due_;
  Clock::time_point startup_end_;
  bool received_ = false;
};

}  // namespace focusdepth
