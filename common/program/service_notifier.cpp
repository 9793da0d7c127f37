#include "program/service_notifier.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "program/log.hpp"

namespace focusdepth {
namespace {

// The socket name in sockaddr_un form: a path as is, "@name" with a leading NUL (the abstract namespace, whose
// name is the bytes up to the given length, no terminator). False for a name of neither form, or too long.
bool to_address(const std::string& name, sockaddr_un& address, socklen_t& length) {
  address = {};
  address.sun_family = AF_UNIX;
  if (name.size() < 2 || (name[0] != '/' && name[0] != '@') || name.size() >= sizeof address.sun_path) return false;
  std::memcpy(address.sun_path, name.data(), name.size());
  if (name[0] == '@') address.sun_path[0] = '\0';
  length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
  return true;
}

// $WATCHDOG_USEC for this process: none when absent, or when $WATCHDOG_PID names another process (a parent's
// watchdog inherited by a child is not the child's to kick).
std::optional<std::chrono::microseconds> watchdog_from_environment(const std::string& program) {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr) return std::nullopt;
  if (const char* pid = std::getenv("WATCHDOG_PID")) {
    char* end = nullptr;
    const long long value = std::strtoll(pid, &end, 10);
    if (end == pid || *end != '\0' || value <= 0) {
      log_printf(LogLevel::warn, "%s: WATCHDOG_PID '%s' is not a process id: watchdog ignored", program.c_str(), pid);
      return std::nullopt;
    }
    if (value != static_cast<long long>(::getpid())) return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(usec, &end, 10);
  if (end == usec || *end != '\0' || value == 0 || errno == ERANGE || usec[0] == '-') {
    log_printf(LogLevel::warn, "%s: WATCHDOG_USEC '%s' is not a positive number of microseconds: watchdog ignored",
               program.c_str(), usec);
    return std::nullopt;
  }
  return std::chrono::microseconds(static_cast<std::chrono::microseconds::rep>(value));
}

}  // namespace

ServiceNotifier::ServiceNotifier(std::string program, std::string socket,
                                 std::optional<std::chrono::microseconds> watchdog)
    : program_(std::move(program)), socket_(std::move(socket)), watchdog_(watchdog) {}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

ServiceNotifier::ServiceNotifier(ServiceNotifier&& other) noexcept
    : program_(std::move(other.program_)),
      socket_(std::exchange(other.socket_, {})),
      watchdog_(std::exchange(other.watchdog_, std::nullopt)),
      fd_(std::exchange(other.fd_, -1)),
      failures_(other.failures_) {}

ServiceNotifier& ServiceNotifier::operator=(ServiceNotifier&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    program_ = std::move(other.program_);
    socket_ = std::exchange(other.socket_, {});
    watchdog_ = std::exchange(other.watchdog_, std::nullopt);
    fd_ = std::exchange(other.fd_, -1);
    failures_ = other.failures_;
  }
  return *this;
}

ServiceNotifier ServiceNotifier::from_environment(const std::string& program) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  if (socket == nullptr || socket[0] == '\0') return ServiceNotifier();
  sockaddr_un address;
  socklen_t length = 0;
  if (!to_address(socket, address, length)) {
    log_printf(LogLevel::warn,
               "%s: NOTIFY_SOCKET '%s' is neither an absolute path nor an @abstract name: systemd is not told",
               program.c_str(), socket);
    return ServiceNotifier();
  }
  return ServiceNotifier(program, socket, watchdog_from_environment(program));
}

bool ServiceNotifier::ready(const std::string& status) {
  return send(status.empty() ? "READY=1" : "READY=1\nSTATUS=" + status);
}

bool ServiceNotifier::stopping() { return send("STOPPING=1"); }

bool ServiceNotifier::watchdog() { return send("WATCHDOG=1"); }

bool ServiceNotifier::status(const std::string& text) { return send("STATUS=" + text); }

bool ServiceNotifier::send(const std::string& message) {
  if (!active()) return false;
  sockaddr_un address;
  socklen_t length = 0;
  const char* error = nullptr;
  if (!to_address(socket_, address, length)) {
    error = "not an absolute path or @abstract name";
  } else {
    if (fd_ < 0) fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    // MSG_NOSIGNAL: a vanished listener is an error returned, not a SIGPIPE.
    if (fd_ >= 0 &&
        ::sendto(fd_, message.data(), message.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&address),
                 length) == static_cast<ssize_t>(message.size()))
      return true;
    error = std::strerror(errno);
  }
  if (failures_++ == 0) {
    log_printf(LogLevel::warn, "%s: cannot tell systemd at NOTIFY_SOCKET %s (%s): %s (further failures not shown)",
               program_.c_str(), socket_.c_str(), message.substr(0, message.find('\n')).c_str(), error);
  }
  return false;
}

}  // namespace focusdepth
