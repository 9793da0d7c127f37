// SerialTransport's link watch: a port whose other end went away (a pulled USB cable, the emulator's pty closed)
// reports link_up() false without any exchange, and reads then fail as not_connected.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "lens/lens_error.hpp"
#include "lens/serial_transport.hpp"

namespace focusdepth {
namespace {

TEST(SerialLink, HangUpIsSeenWithoutAnExchange) {
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialTransport port(name);
  EXPECT_TRUE(port.link_up());
  ::close(slave);   // the device side lets go of the line entirely:
  ::close(master);  // the host's port hangs up
  EXPECT_FALSE(port.link_up());
  std::vector<std::uint8_t> buffer(4);
  try {
    port.read(buffer, std::chrono::milliseconds(20));
    FAIL() << "read on a hung-up port returned";
  } catch (const LensError& e) {
    EXPECT_EQ(e.kind(), LensErrorKind::not_connected);
  }
}

}  // namespace
}  // namespace focusdepth
