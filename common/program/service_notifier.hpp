#pragma once
// Telling systemd how a service is doing, with its notify protocol (sd_notify(3)) spoken by hand rather than with
// libsystemd: one datagram of "KEY=VALUE" lines to the AF_UNIX socket named by $NOTIFY_SOCKET (a path, or "@name"
// in the abstract namespace). Type=notify units wait for READY=1; WatchdogSec= units want WATCHDOG=1 within
// $WATCHDOG_USEC. Outside systemd the variable is absent and every call is a no-op, so the services run the same
// from a shell, a test or the demo.
#include <chrono>
#include <optional>
#include <string>

namespace focusdepth {

class ServiceNotifier {
 public:
  // Silent: tells nobody (what from_environment gives when $NOTIFY_SOCKET is absent).
  ServiceNotifier() = default;
  // `socket` is $NOTIFY_SOCKET's form ("/run/systemd/notify", "@name"); `watchdog` the interval systemd expects
  // kicks within, none for a unit without WatchdogSec=. `program` prefixes the one message a failure prints.
  ServiceNotifier(std::string program, std::string socket, std::optional<std::chrono::microseconds> watchdog);
  ~ServiceNotifier();
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  ServiceNotifier(ServiceNotifier&& other) noexcept;
  ServiceNotifier& operator=(ServiceNotifier&& other) noexcept;

  // $NOTIFY_SOCKET, and $WATCHDOG_USEC when $WATCHDOG_PID is absent or this process (sd_watchdog_enabled's rule).
  // A malformed value is named in one message on stderr and ignored: the service runs, unsupervised.
  static ServiceNotifier from_environment(const std::string& program);

  bool active() const { return !socket_.empty(); }
  // The interval systemd restarts the service after when no WATCHDOG=1 came; none when not supervised.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }

  // Each sends one datagram; false when not active or the send failed (the first failure prints one message on
  // stderr naming the socket and the error; later ones are only counted, as kicks come twice an interval).
  bool ready(const std::string& status = {});  // READY=1 (+ STATUS=)
  bool stopping();                             // STOPPING=1: the stop has begun
  bool watchdog();                             // WATCHDOG=1: alive
  bool status(const std::string& text);        // STATUS=, shown by systemctl status
  int failures() const { return failures_; }

 private:
  bool send(const std::string& message);

  std::string program_;
  std::string socket_;
  std::optional<std::chrono::microseconds> watchdog_;
  int fd_ = -1;
  int failures_ = 0;
};

}  // namespace focusdepth
