#include "program/watchdog_kicker.hpp"

#include "program/service_notifier.hpp"

namespace focusdepth {

WatchdogKicker::WatchdogKicker(ServiceNotifier& notifier) : notifier_(notifier) {
  if (const auto interval = notifier.watchdog_interval(); interval && notifier.active()) {
    period_ = std::chrono::duration_cast<Clock::duration>(*interval) / 2;
  }
}

void WatchdogKicker::alive(Clock::time_point now) {
  if (!period_ || (last_ && now - *last_ < *period_)) return;
  last_ = now;  // also after a failed send: the next try is a period later, not on every pass
  if (notifier_.watchdog()) ++kicks_;
}

}  // namespace focusdepth
