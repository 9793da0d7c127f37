#pragma once
// The watchdog kicks of a service's work loop: the loop calls alive() on every pass, and a WATCHDOG=1 goes out
// when half the watchdog interval has passed since the last one (systemd's advice), so a loop running every few
// milliseconds sends two datagrams an interval, not hundreds. Kicking from the loop that does the work, not from a
// timer thread of its own, is the point: a loop that hangs (a deadlock, an endless fit, SIGSTOP) stops the kicks,
// and systemd restarts the service after the interval.
#include <chrono>
#include <cstdint>
#include <optional>

namespace focusdepth {

class ServiceNotifier;

class WatchdogKicker {
 public:
  using Clock = std::chrono::steady_clock;

  // Kicks through `notifier` (kept by reference) at half its watchdog interval; never when it has none.
  explicit WatchdogKicker(ServiceNotifier& notifier);

  // The loop is alive at `now`: kicks when the first time or half the interval since the last kick.
  void alive(Clock::time_point now = Clock::now());

  // Half the interval: the loop's own period must be well below it. None when not supervised.
  std::optional<Clock::duration> period() const { return period_; }
  std::uint64_t kicks() const { return kicks_; }

 private:
  ServiceNotifier& notifier_;
  std::optional<Clock::duration> period_;
  std::optional<Clock::time_point> last_;
  std::uint64_t kicks_ = 0;
};

}  // namespace focusdepth
