#include "lens/serial_transport.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "lens/lens_error.hpp"

namespace focusdepth {

SerialTransport::SerialTransport(const std::string& device) : device_(device) {
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) fail("cannot open");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    errno = e;
    fail("not a serial port (tcgetattr)");
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cflag = (tio.c_cflag & ~static_cast<tcflag_t>(CSIZE)) | CS8;
  tio.c_cc[VMIN] = 0;  // reads never block: poll() does the waiting
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, B115200);
  ::cfsetospeed(&tio, B115200);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    errno = e;
    fail("cannot configure 115200 8N1 raw");
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialTransport::~SerialTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialTransport::fail(const std::string& what) const {
  throw LensError(LensErrorKind::not_connected, "lens " + describe() + ": " + what + ": " + std::strerror(errno));
}

void SerialTransport::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) fail("write timed out");
    } else if (n < 0 && errno != EINTR) {
      fail("write failed");
    }
  }
  ::tcdrain(fd_);
}

std::size_t SerialTransport::read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::size_t got = 0;
  while (got < out.size()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() < 0) break;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) fail("poll failed");
    if (r == 0) break;
    if (p.revents & (POLLERR | POLLNVAL)) {
      errno = EIO;  // poll() succeeded: errno would be stale
      fail("device error (hang-up)");
    }
    const ssize_t n = ::read(fd_, out.data() + got, out.size() - got);
    if (n > 0) {
      got += static_cast<std::size_t>(n);
    } else if (n == 0 || (p.revents & POLLHUP)) {
      errno = EIO;
      fail("device closed");
    } else if (errno != EAGAIN && errno != EINTR) {
      fail("read failed");
    }
  }
  return got;
}

bool SerialTransport::link_up() const {
  pollfd p{fd_, 0, 0};  // no events asked: hang-up and error are always reported
  return ::poll(&p, 1, 0) >= 0 && !(p.revents & (POLLHUP | POLLERR | POLLNVAL));
}

void SerialTransport::discard_input() {
  ::tcflush(fd_, TCIFLUSH);
  // tcflush drops what the kernel holds; bytes still on their way (a late reply) are drained for a moment too.
  std::uint8_t scratch[64];
  while (read(scratch, std::chrono::milliseconds(2)) > 0) {
  }
}

}  // namespace focusdepth
