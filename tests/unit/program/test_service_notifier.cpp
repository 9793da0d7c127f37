// The notify protocol against a real AF_UNIX datagram socket, as systemd listens on it: a path in a temporary
// folder, and a name in the abstract namespace.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "program/service_notifier.hpp"
#include "program/watchdog_kicker.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;

namespace {

// systemd's end: a bound datagram socket; receive() returns the next datagram, or nullopt when none is waiting.
class NotifyListener {
 public:
  // `name`: a path, or "@name" for the abstract namespace.
  explicit NotifyListener(std::string name) : name_(std::move(name)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    name_.copy(address.sun_path, sizeof address.sun_path - 1);
    if (name_[0] == '@') address.sun_path[0] = '\0';
    if (name_[0] == '/') std::filesystem::remove(name_);  // left by an earlier run that crashed
    const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) == 0;
  }
  ~NotifyListener() {
    if (fd_ >= 0) ::close(fd_);
    if (name_[0] == '/') std::filesystem::remove(name_);
  }
  bool bound() const { return bound_; }
  const std::string& name() const { return name_; }

  std::optional<std::string> receive() {
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n < 0) return std::nullopt;
    return std::string(buffer, static_cast<std::size_t>(n));
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string temp_socket_path() {
  const auto dir = std::filesystem::temp_directory_path() / ("fd_notify_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / "notify").string();
}

// Sets (or unsets, for nullopt) an environment variable for one test, restoring it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST(ServiceNotifier, SendsReadyStoppingAndWatchdogToAPathSocket) {
  NotifyListener systemd(temp_socket_path());
  ASSERT_TRUE(systemd.bound());
  ServiceNotifier notifier("test", systemd.name(), std::nullopt);
  ASSERT_TRUE(notifier.active());
  EXPECT_TRUE(notifier.ready());
  EXPECT_EQ(systemd.receive(), "READY=1");
  EXPECT_TRUE(notifier.ready("protected speed 4.2 m/s"));
  EXPECT_EQ(systemd.receive(), "READY=1\nSTATUS=protected speed 4.2 m/s");
  EXPECT_TRUE(notifier.watchdog());
  EXPECT_EQ(systemd.receive(), "WATCHDOG=1");
  EXPECT_TRUE(notifier.stopping());
  EXPECT_EQ(systemd.receive(), "STOPPING=1");
  EXPECT_EQ(systemd.receive(), std::nullopt);
  EXPECT_EQ(notifier.failures(), 0);
}

TEST(ServiceNotifier, AbstractNamespaceNameStartsWithAt) {
  NotifyListener systemd("@focusdepth-test-notify-" + std::to_string(::getpid()));
  ASSERT_TRUE(systemd.bound());
  ScopedEnv socket("NOTIFY_SOCKET", systemd.name());
  ScopedEnv usec("WATCHDOG_USEC", std::nullopt);
  ServiceNotifier notifier = ServiceNotifier::from_environment("test");
  EXPECT_TRUE(notifier.ready());
  EXPECT_EQ(systemd.receive(), "READY=1");
  // The abstract name is not a file: nothing was created by that name in the working folder.
  EXPECT_FALSE(std::filesystem::exists(systemd.name()));
}

TEST(ServiceNotifier, AbsentVariableIsANoOp) {
  NotifyListener systemd(temp_socket_path());
  ASSERT_TRUE(systemd.bound());
  ScopedEnv socket("NOTIFY_SOCKET", std::nullopt);
  ScopedEnv usec("WATCHDOG_USEC", "1000000");
  ServiceNotifier notifier = ServiceNotifier::from_environment("test");
  EXPECT_FALSE(notifier.active());
  EXPECT_FALSE(notifier.watchdog_interval().has_value());
  testing::internal::CaptureStderr();
  EXPECT_FALSE(notifier.ready());
  EXPECT_FALSE(notifier.watchdog());
  EXPECT_FALSE(notifier.stopping());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // not an error: just not under systemd
  EXPECT_EQ(notifier.failures(), 0);
  EXPECT_EQ(systemd.receive(), std::nullopt);
}

TEST(ServiceNotifier, WatchdogIntervalIsWatchdogUsecForThisProcessOnly) {
  ScopedEnv socket("NOTIFY_SOCKET", "/run/systemd/notify");
  {
    ScopedEnv usec("WATCHDOG_USEC", "3000000");
    ScopedEnv pid("WATCHDOG_PID", std::nullopt);
    EXPECT_EQ(ServiceNotifier::from_environment("test").watchdog_interval(), std::chrono::microseconds(3s));
  }
  {
    ScopedEnv usec("WATCHDOG_USEC", "3000000");
    ScopedEnv pid("WATCHDOG_PID", std::to_string(::getpid()));
    EXPECT_EQ(ServiceNotifier::from_environment("test").watchdog_interval(), std::chrono::microseconds(3s));
  }
  {
    // Inherited from a supervised parent: not ours to kick.
    ScopedEnv usec("WATCHDOG_USEC", "3000000");
    ScopedEnv pid("WATCHDOG_PID", std::to_string(::getppid()));
    EXPECT_FALSE(ServiceNotifier::from_environment("test").watchdog_interval().has_value());
  }
  ScopedEnv usec("WATCHDOG_USEC", std::nullopt);
  EXPECT_FALSE(ServiceNotifier::from_environment("test").watchdog_interval().has_value());
}

TEST(ServiceNotifier, MalformedVariablesAreNamedAndIgnored) {
  for (const std::string bad : {"0", "-5", "abc", "12x"}) {
    ScopedEnv socket("NOTIFY_SOCKET", "/run/systemd/notify");
    ScopedEnv usec("WATCHDOG_USEC", bad);
    testing::internal::CaptureStderr();
    const ServiceNotifier notifier = ServiceNotifier::from_environment("depth_fit");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_TRUE(notifier.active()) << bad;  // readiness still goes out
    EXPECT_FALSE(notifier.watchdog_interval().has_value()) << bad;
    EXPECT_THAT(err, testing::EndsWith(" WARN depth_fit: WATCHDOG_USEC '" + bad +
                                       "' is not a positive number of microseconds: watchdog ignored\n"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  ScopedEnv socket("NOTIFY_SOCKET", "relative/notify");
  testing::internal::CaptureStderr();
  const ServiceNotifier notifier = ServiceNotifier::from_environment("depth_fit");
  EXPECT_NE(testing::internal::GetCapturedStderr().find("NOTIFY_SOCKET 'relative/notify' is neither"),
            std::string::npos);
  EXPECT_FALSE(notifier.active());
}

TEST(ServiceNotifier, AFailedSendIsReportedOnceAndCounted) {
  const std::string path = temp_socket_path() + ".nobody";  // no listener
  ServiceNotifier notifier("brake_monitor", path, std::chrono::microseconds(1s));
  testing::internal::CaptureStderr();
  EXPECT_FALSE(notifier.ready());
  EXPECT_FALSE(notifier.watchdog());
  EXPECT_FALSE(notifier.watchdog());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(notifier.failures(), 3);
  EXPECT_THAT(err, testing::EndsWith(" WARN brake_monitor: cannot tell systemd at NOTIFY_SOCKET " + path +
                                     " (READY=1): No such file or directory (further failures not shown)\n"));
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;  // said once
}

TEST(WatchdogKicker, KicksAtHalfTheIntervalHoweverOftenTheLoopPasses) {
  NotifyListener systemd(temp_socket_path());
  ASSERT_TRUE(systemd.bound());
  ServiceNotifier notifier("test", systemd.name(), std::chrono::microseconds(2s));
  WatchdogKicker kicker(notifier);
  ASSERT_EQ(kicker.period(), WatchdogKicker::Clock::duration(1s));
  const auto t0 = WatchdogKicker::Clock::time_point(100s);
  // A loop passing every 20 ms for 3.01 s: kicks at 0, 1, 2 and 3 s.
  int datagrams = 0;
  for (auto t = t0; t <= t0 + 3010ms; t += 20ms) {
    kicker.alive(t);
    while (const auto message = systemd.receive()) {
      EXPECT_EQ(*message, "WATCHDOG=1");
      ++datagrams;
    }
  }
  EXPECT_EQ(datagrams, 4);
  EXPECT_EQ(kicker.kicks(), 4u);
}

TEST(WatchdogKicker, NoWatchdogNoKicks) {
  NotifyListener systemd(temp_socket_path());
  ASSERT_TRUE(systemd.bound());
  ServiceNotifier notifier("test", systemd.name(), std::nullopt);  // Type=notify without WatchdogSec=
  WatchdogKicker kicker(notifier);
  EXPECT_FALSE(kicker.period().has_value());
  kicker.alive();
  kicker.alive(WatchdogKicker::Clock::now() + 1h);
  EXPECT_EQ(systemd.receive(), std::nullopt);
  EXPECT_EQ(kicker.kicks(), 0u);
}
