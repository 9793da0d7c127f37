// UsbTransport and a LensDriver session over libusb, against a Lens Driver 4 emulated on a umockdev USB bus:
// discovery by VID/PID and serial, kernel driver detach + claim, the CDC line coding on the wire, the handshake,
// a focal-power command byte-exact with its CRC on both firmware types, a silent device (timeouts, cancelled
// transfers, bounded retries) and a pulled cable.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "lens/lens_driver.hpp"
#include "lens/lens_error.hpp"
#include "lens/usb_transport.hpp"
#include "usb_lens_testbed.hpp"
#include "../lens/lens_error_of.hpp"

namespace focusdepth {
namespace {

using std::chrono::milliseconds;

bool ends_with(const std::vector<std::uint8_t>& all, const std::vector<std::uint8_t>& tail) {
  return all.size() >= tail.size() && std::equal(tail.begin(), tail.end(), all.end() - static_cast<long>(tail.size()));
}

TEST(UsbTransport, ListsTheLensDriverWithItsSerialNumber) {
  UsbLensTestbed bed({}, "OPT12345", 4);
  const auto found = UsbTransport::list();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].bus, 1);
  EXPECT_EQ(found[0].address, 4);
  EXPECT_EQ(found[0].serial, "OPT12345");
  EXPECT_EQ(found[0].to_string(), "usb 001/004 serial OPT12345");
}

TEST(UsbTransport, DetachesCdcAcmClaimsAndSetsLineCoding115200_8N1) {
  UsbLensTestbed bed;
  {
    UsbTransport transport;
    const auto r = bed.record();
    EXPECT_EQ(r.detached, (std::vector<int>{0, 1}));  // cdc_acm let go of both interfaces of the function
    EXPECT_EQ(r.claimed, (std::vector<int>{0, 1}));
    // dwDTERate 115200 little-endian, 1 stop bit, no parity, 8 data bits; to the control interface.
    EXPECT_EQ(r.line_coding, (std::vector<std::uint8_t>{0x00, 0xC2, 0x01, 0x00, 0, 0, 8}));
    EXPECT_EQ(r.line_coding_interface, 0);
    EXPECT_EQ(r.control_line_state, 0x3);  // DTR | RTS
    EXPECT_EQ(transport.describe(), "usb 001/004 serial OPT12345");
  }
  const auto r = bed.record();
  EXPECT_EQ(r.released, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.attached, (std::vector<int>{0, 1}));  // /dev/ttyACM* comes back after us
}

TEST(UsbTransport, PicksTheSerialNumberAskedFor) {
  UsbLensTestbed bed({}, "OPT12345");
  EXPECT_EQ(UsbTransport("OPT12345").id().serial, "OPT12345");
  LensErrorKind kind{};
  const std::string message = error_of([] { UsbTransport t("OPT99999"); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  EXPECT_NE(message.find("03eb:2018 serial OPT99999"), std::string::npos) << message;
  EXPECT_NE(message.find("found serial OPT12345"), std::string::npos) << message;
}

TEST(UsbTransport, NoDeviceIsNotConnected) {
  UsbLensTestbed bed;
  bed.unplug();
  LensErrorKind kind{};
  const std::string message = error_of([] { UsbTransport t; }, &kind);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  EXPECT_NE(message.find("no device 03eb:2018"), std::string::npos) << message;
}

TEST(UsbTransport, HandshakeAndSessionOverBulkEndpoints) {
  EmulatedLensConfig cfg;
  cfg.serial = "LENS0042";
  UsbLensTestbed bed(cfg);
  UsbTransport transport;
  LensDriver driver(transport);
  const LensInfo info = driver.open();
  EXPECT_EQ(info.serial, "LENS0042");
  EXPECT_EQ(info.firmware, LensFirmware::A);
  EXPECT_EQ(info.version.to_string(), "1.9.1.0");
  const auto out = bed.record().bulk_out;
  ASSERT_GE(out.size(), 5u);
  EXPECT_EQ(std::string(out.begin(), out.begin() + 5), "Start");  // the handshake goes first, without CRC
  EXPECT_EQ(driver.retries_used(), 0);
  EXPECT_NEAR(driver.read_temperature_c(), cfg.temperature_c, 0.0625);
}

// Reference test vector: PwDA raw 2000 → 50 77 44 41 07 D0 00 00, CRC-16/ARC 31 FD (low byte first). Raw 2000 is
// 10 dpt on firmware type B and 5 dpt on type A (+5 dpt offset): the same bytes leave the host for both.
class UsbFocalPower : public ::testing::TestWithParam<std::pair<LensFirmware, double>> {};

TEST_P(UsbFocalPower, CommandIsByteExactWithItsCrc) {
  const auto [firmware, dpt] = GetParam();
  EmulatedLensConfig cfg;
  cfg.firmware = firmware;
  cfg.min_dpt = -2.0;
  cfg.settle = std::chrono::microseconds(1000);
  UsbLensTestbed bed(cfg);
  UsbTransport transport;
  LensDriver driver(transport);
  driver.open();
  driver.set_focal_power(dpt);
  EXPECT_TRUE(ends_with(bed.record().bulk_out, {0x50, 0x77, 0x44, 0x41, 0x07, 0xD0, 0x00, 0x00, 0x31, 0xFD}));
  std::this_thread::sleep_for(milliseconds(5));
  EXPECT_NEAR(bed.applied_power_dpt(), dpt, LensDriver::kPowerResolutionDpt);
  EXPECT_NEAR(driver.read_focal_power(), dpt, LensDriver::kPowerResolutionDpt);
}

INSTANTIATE_TEST_SUITE_P(Firmware, UsbFocalPower,
                         ::testing::Values(std::pair{LensFirmware::A, 5.0}, std::pair{LensFirmware::B, 10.0}),
                         [](const auto& info) { return std::string(1, to_letter(info.param.first)); });

TEST(UsbTransport, SilentDeviceTimesOutAndCancelsTheTransfer) {
  UsbLensTestbed bed;
  UsbTransport transport;
  LensDriver driver(transport, LensDriverOptions{.reply_timeout = milliseconds(40), .attempts = 3});
  driver.open();
  bed.set_silent(true);
  std::vector<std::uint8_t> buffer(8);
  EXPECT_EQ(transport.read(buffer, milliseconds(30)), 0u);
  EXPECT_GE(bed.record().discarded_urbs, 1);  // the pending IN transfer was cancelled, not left behind

  LensErrorKind kind{};
  const std::string message = error_of([&] { driver.read_temperature_c(); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::timeout);
  EXPECT_NE(message.find("TCA failed 3 time(s), last: no reply"), std::string::npos) << message;
  EXPECT_NE(message.find("usb 001/004"), std::string::npos) << message;

  bed.set_silent(false);  // the device answers again: the next exchange is clean (no stale bytes)
  EXPECT_NEAR(driver.read_temperature_c(), 30.0, 0.0625);
}

TEST(UsbTransport, PulledCableIsNotConnectedNeverSuccess) {
  UsbLensTestbed bed;
  UsbTransport transport;
  LensDriver driver(transport);
  driver.open();
  bed.unplug();
  LensErrorKind kind{};
  std::string message = error_of([&] { driver.read_temperature_c(); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  EXPECT_NE(message.find("device unplugged"), std::string::npos) << message;
  message = error_of([&] { driver.set_focal_power(12.0); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  EXPECT_NE(message.find("write failed"), std::string::npos) << message;
}

// lens_control polls link_up() between commands; a pulled cable must show there without a command failing first.
TEST(UsbTransport, PulledCableTakesTheLinkDownWithoutAnExchange) {
  UsbLensTestbed bed;
  UsbTransport transport;
  LensDriver driver(transport);
  driver.open();
  EXPECT_TRUE(transport.link_up());
  const std::size_t written = bed.record().bulk_out.size();
  bed.unplug();
  // The removal reaches libusb as a uevent, asynchronously: wait for it (a functional bound, not a speed check).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (transport.link_up() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(transport.link_up());
  EXPECT_EQ(bed.record().bulk_out.size(), written) << "link_up() sent bytes to the lens";
  bed.replug();  // a device back on the bus is a new device: this transport stays down, lens_control reopens
  EXPECT_FALSE(transport.link_up());
}

}  // namespace
}  // namespace focusdepth
