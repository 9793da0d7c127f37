#include "brake/depth_watchdog.hpp"

namespace focusdepth {

DepthWatchdog::DepthWatchdog(Clock::duration deadline, Clock::duration startup_grace, Clock::time_point start)
    : deadline_(deadline), due_(start + startup_grace), startup_end_(due_) {}

void DepthWatchdog::on_map(Clock::time_point now) {
  received_ = true;
  due_ = now + deadline_;
}

}  // namespace focusdepth
