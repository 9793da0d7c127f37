// LensDriver against the EmulatedLens device model: a full session on both firmware types, settle behaviour,
// refusal of out-of-range targets, and bounded retries on corrupt replies and silence. Also the real serial path:
// SerialTransport on a pseudo-terminal served by the model.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <thread>

#include "lens/emulated_lens.hpp"
#include "lens/emulated_lens_transport.hpp"
#include "lens/lens_driver.hpp"
#include "lens/serial_transport.hpp"
#include "lens_error_of.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

// A manual clock so settle times are exact and tests never sleep.
struct FakeClock {
  EmulatedLens::Clock::time_point t{};
  std::function<EmulatedLens::Clock::time_point()> fn() {
    return [this] { return t; };
  }
};

using ModelTransport = EmulatedLensTransport;

class LensSession : public ::testing::TestWithParam<LensFirmware> {};

TEST_P(LensSession, OpensSetsAndReadsBack) {
  FakeClock clock;
  EmulatedLensConfig cfg;
  cfg.firmware = GetParam();
  cfg.serial = "LD123456";
  EmulatedLens lens(cfg, clock.fn());
  ModelTransport transport(lens);
  LensDriver driver(transport);
  const LensInfo info = driver.open();
  EXPECT_EQ(info.firmware, GetParam());
  EXPECT_EQ(info.serial, "LD123456");
  EXPECT_EQ(info.version.to_string(), "1.9.1.0");
  EXPECT_NEAR(info.range.min_dpt, 8.3, 1e-9);
  EXPECT_NEAR(info.range.max_dpt, 20.0, 1e-9);
  EXPECT_TRUE(lens.focal_power_mode());
  EXPECT_EQ(driver.read_mode(), LensMode::focal_power);

  const double before = driver.read_focal_power();
  driver.set_focal_power(17.85);
  EXPECT_NEAR(lens.config().settle.count(), 5000, 0);
  clock.t += 1ms;  // not settled: the lens is still where it was
  EXPECT_NEAR(driver.read_focal_power(), before, LensDriver::kPowerResolutionDpt);
  clock.t += 5ms;
  EXPECT_NEAR(driver.read_focal_power(), 17.85, LensDriver::kPowerResolutionDpt);
  EXPECT_NEAR(driver.read_temperature_c(), 30.0, 1e-9);
  EXPECT_EQ(driver.retries_used(), 0);
}

INSTANTIATE_TEST_SUITE_P(Firmware, LensSession, ::testing::Values(LensFirmware::A, LensFirmware::B),
                         [](const auto& info) { return std::string(1, to_letter(info.param)); });

TEST(LensDriverErrors, OutOfRangeIsRefusedNotClamped) {
  FakeClock clock;
  EmulatedLens lens({}, clock.fn());
  ModelTransport transport(lens);
  LensDriver driver(transport);
  driver.open();
  const int writes = transport.writes();
  LensErrorKind kind{};
  EXPECT_NE(error_of([&] { driver.set_focal_power(25.0); }, &kind).find("outside the lens's range"), std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_EQ(transport.writes(), writes) << "nothing may be sent for a refused target";
  EXPECT_FALSE(error_of([&] { driver.set_focal_power(std::numeric_limits<double>::quiet_NaN()); }).empty());
}

TEST(LensDriverErrors, SetBeforeFocalPowerModeIsAnError) {
  EmulatedLens lens({});
  ModelTransport transport(lens);
  LensDriver driver(transport);
  LensErrorKind kind{};
  EXPECT_FALSE(error_of([&] { driver.set_focal_power(10.0); }, &kind).empty());
  EXPECT_EQ(kind, LensErrorKind::not_connected);
}

TEST(LensDriverErrors, AnOccasionalBadCrcIsRetried) {
  EmulatedLensConfig cfg;
  cfg.bad_crc_every = 3;  // every third reply corrupt
  EmulatedLens lens(cfg);
  ModelTransport transport(lens);
  LensDriver driver(transport);
  EXPECT_NO_THROW(driver.open());
  for (int i = 0; i < 6; ++i) EXPECT_NO_THROW(driver.read_temperature_c());
  EXPECT_GT(driver.retries_used(), 0);
}

TEST(LensDriverErrors, PersistentBadCrcFailsAfterTheAttempts) {
  EmulatedLensConfig cfg;
  cfg.bad_crc_every = 1;
  EmulatedLens lens(cfg);
  ModelTransport transport(lens);
  LensDriver driver(transport, LensDriverOptions{.attempts = 4});
  LensErrorKind kind{};
  const std::string m = error_of([&] { driver.open(); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::bad_reply);
  EXPECT_NE(m.find("H failed 4 time(s)"), std::string::npos) << m;
  EXPECT_NE(m.find("CRC mismatch"), std::string::npos) << m;
  EXPECT_EQ(driver.retries_used(), 3);
}

TEST(LensDriverErrors, SilenceIsATimeoutAndAFailedHandshakeIsNotConnected) {
  EmulatedLensConfig cfg;
  cfg.silent_after = 6;  // H, V, X, PwTA, MwCA, then one more, then nothing
  EmulatedLens lens(cfg);
  ModelTransport transport(lens);
  LensDriver driver(transport);
  driver.open();
  EXPECT_NO_THROW(driver.read_temperature_c());
  LensErrorKind kind{};
  const std::string m = error_of([&] { driver.read_temperature_c(); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::timeout);
  EXPECT_NE(m.find("TCA failed 3 time(s), last: no reply"), std::string::npos) << m;
  EXPECT_NE(error_of([&] { driver.handshake(); }, &kind).find("handshake"), std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
}

TEST(LensDriverErrors, FirmwareMismatchAndTemperatureAreNamed) {
  {
    EmulatedLensConfig cfg;
    cfg.firmware = LensFirmware::B;
    EmulatedLens lens(cfg);
    ModelTransport transport(lens);
    LensDriver driver(transport, LensDriverOptions{.firmware = LensFirmware::A});
    LensErrorKind kind{};
    EXPECT_NE(error_of([&] { driver.open(); }, &kind).find("firmware type B, configured A"), std::string::npos);
    EXPECT_EQ(kind, LensErrorKind::device_error);
  }
  {
    EmulatedLensConfig cfg;
    cfg.temperature_c = 75.0;  // above the default 60 degC upper limit
    EmulatedLens lens(cfg);
    ModelTransport transport(lens);
    LensDriver driver(transport);
    LensErrorKind kind{};
    EXPECT_NE(error_of([&] { driver.open(); }, &kind).find("temperature outside the user range"), std::string::npos);
    EXPECT_EQ(kind, LensErrorKind::temperature);
    EXPECT_FALSE(driver.is_open());
  }
}

TEST(EmulatedLensModel, DropsBadCrcAndResynchronises) {
  EmulatedLens lens({});
  LensBytes bad = firmware_type_request().wire;
  bad.back() ^= 0xFF;
  EXPECT_TRUE(lens.receive(bad).empty());
  EXPECT_EQ(lens.bad_crcs(), 1);
  // Garbage, then a command split across two writes: the garbage is skipped, the command answered once whole.
  LensBytes wire = temperature_request().wire;
  LensBytes first{'?', '!'};
  first.insert(first.end(), wire.begin(), wire.begin() + 2);
  EXPECT_TRUE(lens.receive(first).empty());
  const LensBytes reply = lens.receive(std::span(wire).subspan(2));
  EXPECT_EQ(lens.discarded_bytes(), 2);
  EXPECT_NO_THROW(check_reply(temperature_request(), reply));
}

// The real serial path: termios on the slave side of a pty, the model on the master side in a thread.
// The continuous sweep: the driver starts the triangle (confirmed by MMA), the model's PrDA follows the waveform,
// and MwCA brings back focal-power mode holding the power the waveform had.
TEST_P(LensSession, TriangleRunsAndReadsBackTheWaveform) {
  FakeClock clock;
  clock.t += 100s;
  EmulatedLensConfig cfg;
  cfg.firmware = GetParam();
  EmulatedLens lens(cfg, clock.fn());
  ModelTransport transport(lens);
  LensDriver driver(transport);
  driver.open();
  const LensDriver::TriangleApplied applied = driver.start_triangle(10.0, 18.0, 0.1);
  EXPECT_EQ(applied.frequency_mhz, 10000u);
  EXPECT_DOUBLE_EQ(applied.period_s, 0.1);
  EXPECT_EQ(driver.read_mode(), LensMode::triangle);
  ASSERT_TRUE(lens.triangle().has_value());
  EXPECT_NEAR(driver.read_focal_power(), 10.0, LensDriver::kPowerResolutionDpt);  // starts low, rising
  clock.t += 25ms;
  EXPECT_NEAR(driver.read_focal_power(), 14.0, LensDriver::kPowerResolutionDpt);
  clock.t += 25ms;
  EXPECT_NEAR(driver.read_focal_power(), 18.0, LensDriver::kPowerResolutionDpt);
  clock.t += 40ms;
  EXPECT_NEAR(driver.read_focal_power(), 11.6, LensDriver::kPowerResolutionDpt);  // falling
  driver.stop_triangle();
  EXPECT_EQ(driver.read_mode(), LensMode::focal_power);
  clock.t += 50ms;
  EXPECT_NEAR(driver.read_focal_power(), 11.6, LensDriver::kPowerResolutionDpt) << "holds where it was";
  driver.set_focal_power(12.0);
  clock.t += 10ms;
  EXPECT_NEAR(driver.read_focal_power(), 12.0, LensDriver::kPowerResolutionDpt);
  EXPECT_EQ(driver.retries_used(), 0);
}

TEST(LensDriverErrors, TriangleOutsideTheRangeIsRefusedBeforeSending) {
  FakeClock clock;
  EmulatedLens lens({}, clock.fn());
  ModelTransport transport(lens);
  LensDriver driver(transport);
  LensErrorKind kind{};
  EXPECT_NE(error_of([&] { driver.start_triangle(10.0, 18.0, 0.1); }, &kind).find("before focal-power mode"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  driver.open();
  const int writes = transport.writes();
  EXPECT_NE(error_of([&] { driver.start_triangle(5.0, 18.0, 0.1); }, &kind).find("triangle low 5.0"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_NE(error_of([&] { driver.start_triangle(10.0, 25.0, 0.1); }, &kind).find("triangle high 25.0"),
            std::string::npos);
  EXPECT_NE(error_of([&] { driver.start_triangle(18.0, 10.0, 0.1); }, &kind).find("must be below"), std::string::npos);
  EXPECT_NE(error_of([&] { driver.start_triangle(10.0, 18.0, -1.0); }, &kind).find("period"), std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::out_of_range);
  EXPECT_EQ(transport.writes(), writes) << "nothing may be sent for refused parameters";
  EXPECT_EQ(driver.read_mode(), LensMode::focal_power);
}

// The model's choice for bad parameters reaching the device: MwQA is ignored, MMA shows the old mode, and the
// driver names it.
TEST(EmulatedLensModel, TriangleWithBadParametersStaysInItsMode) {
  FakeClock clock;
  EmulatedLens lens({}, clock.fn());
  ModelTransport transport(lens);
  LensDriver driver(transport);
  driver.open();
  const auto send = [&](const LensRequest& r) { transport.write(r.wire); };
  // Swing beyond the lens (the driver would refuse it; sent by hand here): MwQA ignored.
  const TriangleRequests t = triangle_requests(4.0, 18.0, 0.1, LensFirmware::A);
  for (const LensRequest* r : {&t.upper, &t.lower, &t.frequency, &t.mode}) send(*r);
  EXPECT_FALSE(lens.triangle().has_value());
  EXPECT_EQ(driver.read_mode(), LensMode::focal_power);
  // No frequency set on a fresh device: ignored as well.
  EmulatedLens fresh({}, clock.fn());
  ModelTransport fresh_transport(fresh);
  LensDriver fresh_driver(fresh_transport);
  fresh_driver.open();
  const TriangleRequests good = triangle_requests(10.0, 18.0, 0.1, LensFirmware::A);
  for (const LensRequest* r : {&good.upper, &good.lower, &good.mode}) fresh_transport.write(r->wire);
  EXPECT_EQ(fresh_driver.read_mode(), LensMode::focal_power);
}

// A device that does not take MwQA (here the command is lost on the way) is reported by start_triangle via MMA.
TEST(LensDriverErrors, TriangleNotTakenIsADeviceError) {
  struct DropsMwQA : ModelTransport {
    using ModelTransport::ModelTransport;
    void write(std::span<const std::uint8_t> bytes) override {
      if (bytes.size() >= 4 && std::equal(kTriangleMode.begin(), kTriangleMode.end(), bytes.begin())) return;
      ModelTransport::write(bytes);
    }
  };
  FakeClock clock;
  EmulatedLens lens({}, clock.fn());
  DropsMwQA transport(lens);
  LensDriver driver(transport);
  driver.open();
  LensErrorKind kind{};
  EXPECT_NE(error_of([&] { driver.start_triangle(10.0, 18.0, 0.1); }, &kind).find("MwQA not taken"),
            std::string::npos);
  EXPECT_EQ(kind, LensErrorKind::device_error);
}

TEST(SerialTransportOnPty, FullSessionThroughTheKernel) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  termios tio{};
  tcgetattr(master, &tio);
  cfmakeraw(&tio);
  tcsetattr(master, TCSANOW, &tio);
  std::atomic<bool> stop{false};
  std::thread device([&] {
    EmulatedLens lens({});
    std::uint8_t buf[256];
    while (!stop) {
      pollfd p{master, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = read(master, buf, sizeof buf);
      if (n <= 0) continue;
      const LensBytes r = lens.receive(std::span(buf, static_cast<std::size_t>(n)));
      if (!r.empty()) {
        ASSERT_EQ(write(master, r.data(), r.size()), static_cast<ssize_t>(r.size()));
      }
    }
  });
  {
    SerialTransport transport(name);
    LensDriver driver(transport, LensDriverOptions{.reply_timeout = 500ms});
    const LensInfo info = driver.open();
    EXPECT_EQ(info.serial, "EMU00001");
    driver.set_focal_power(18.0);
    std::this_thread::sleep_for(20ms);  // the model's settle time is real here (5 ms)
    EXPECT_NEAR(driver.read_focal_power(), 18.0, LensDriver::kPowerResolutionDpt);
  }
  stop = true;
  device.join();
  close(slave);
  close(master);
}

TEST(SerialTransportOnPty, MissingDeviceIsNotConnected) {
  LensErrorKind kind{};
  const std::string m = error_of([] { SerialTransport t("/dev/focusdepth-no-such-lens"); }, &kind);
  EXPECT_EQ(kind, LensErrorKind::not_connected);
  EXPECT_NE(m.find("/dev/focusdepth-no-such-lens: cannot open"), std::string::npos) << m;
  EXPECT_NE(error_of([] { SerialTransport t("/dev/null"); }).find("not a serial port"), std::string::npos);
}

TEST(LensErrorStatus, AValueTheLensCannotTakeIsBadInputTheRestAreDeviceFaults) {
  // The request's fault (exit 2) against the device's (exit 3): a lens timeout is not "bad input".
  EXPECT_EQ(LensError(LensErrorKind::out_of_range, "25 dpt outside").exit_status(), kExitBadInput);
  for (const LensErrorKind k : {LensErrorKind::timeout, LensErrorKind::bad_reply, LensErrorKind::temperature,
                                LensErrorKind::not_connected, LensErrorKind::device_error}) {
    const LensError e(k, "lens");
    EXPECT_EQ(e.exit_status(), kExitDeviceFault) << to_string(k);
    EXPECT_NE(dynamic_cast<const DeviceError*>(&e), nullptr);
  }
}

}  // namespace
}  // namespace focusdepth
