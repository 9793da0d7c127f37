// LensSession: apply = set + settle + read-back, and every failure reported with its kind (never a silent
// success), reconnecting after the device went silent.
#include <gtest/gtest.h>

#include <cmath>

#include "lens/emulated_lens_transport.hpp"
#include "lens/lens_session.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

// The core under test talks to an in-process lens model; the model's clock advances only when the core sleeps.
struct Rig {
  explicit Rig(EmulatedLensConfig lens_cfg = {}, LensSessionOptions cfg = default_config())
      : lens(lens_cfg, [this] { return now; }),
        core(cfg,
             [this](const std::string& device) -> std::unique_ptr<LensTransport> {
               ++opens;
               if (device == "missing") throw LensError(LensErrorKind::not_connected, "lens missing: cannot open");
               return std::make_unique<EmulatedLensTransport>(lens);
             },
             [this](std::chrono::duration<double> d) {
               now += std::chrono::duration_cast<EmulatedLens::Clock::duration>(d);
               slept += d.count();
             }) {}
  static LensSessionOptions default_config() {
    LensSessionOptions c;
    c.device = "emulated";
    return c;
  }
  EmulatedLens::Clock::time_point now{};
  EmulatedLens lens;
  LensSession core;
  int opens = 0;
  double slept = 0;
};

TEST(LensSession, AppliesAndConfirmsByReadBack) {
  Rig rig;
  ASSERT_TRUE(rig.core.connect()) << rig.core.last_error();
  const LensApplyResult r = rig.core.apply(18.25);
  EXPECT_FALSE(r.error) << r.message;
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(r.applied_dpt, 18.25, 0.005);
  EXPECT_NEAR(rig.slept, 0.005, 1e-9) << "one settle period when the lens is on time";
  EXPECT_NEAR(*rig.core.read_temperature_c(), 30.0, 1e-9);
}

TEST(LensSession, ASlowLensIsAnErrorNotASuccess) {
  EmulatedLensConfig slow;
  slow.settle = 50ms;  // ten times the configured settle time
  Rig rig(slow);
  const LensApplyResult r = rig.core.apply(12.0);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::device_error);
  EXPECT_FALSE(r.settled);
  EXPECT_NE(r.message.find("after setting 12"), std::string::npos) << r.message;
}

TEST(LensSession, OutOfRangeKeepsTheSession) {
  Rig rig;
  const LensApplyResult r = rig.core.apply(30.0);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::out_of_range);
  EXPECT_TRUE(std::isnan(r.applied_dpt));
  EXPECT_TRUE(rig.core.connected());
  EXPECT_FALSE(rig.core.apply(10.0).error);
}

TEST(LensSession, SilenceDropsTheSessionAndReconnects) {
  Rig rig;
  ASSERT_FALSE(rig.core.apply(10.0).error);
  rig.lens.set_silent(true);
  const LensApplyResult r = rig.core.apply(11.0);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::timeout);
  EXPECT_NE(r.message.find("no reply"), std::string::npos) << r.message;
  EXPECT_FALSE(rig.core.connected());
  // Still silent: the reconnect's handshake fails and says so.
  const LensApplyResult again = rig.core.apply(11.0);
  ASSERT_TRUE(again.error);
  EXPECT_EQ(*again.error, LensErrorKind::not_connected);
  rig.lens.set_silent(false);
  const LensApplyResult back = rig.core.apply(11.0);
  EXPECT_FALSE(back.error) << back.message;
  EXPECT_EQ(rig.opens, 3);
}

TEST(LensSession, MissingDeviceAndCorruptLensKeepTheirKind) {
  LensSessionOptions cfg = Rig::default_config();
  cfg.device = "missing";
  Rig missing({}, cfg);
  EXPECT_FALSE(missing.core.connect());
  const LensApplyResult r = missing.core.apply(10.0);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::not_connected);
  EXPECT_NE(r.message.find("cannot open"), std::string::npos);

  EmulatedLensConfig corrupt;
  corrupt.bad_crc_every = 1;
  Rig bad(corrupt);
  const LensApplyResult b = bad.core.apply(10.0);
  ASSERT_TRUE(b.error);
  EXPECT_EQ(*b.error, LensErrorKind::bad_reply);
  EXPECT_NE(b.message.find("CRC mismatch"), std::string::npos) << b.message;
}

// The continuous sweep: start_triangle runs the device's triangle and says when it started; a following apply()
// leaves it for focal-power mode; a refused swing is an error of its kind, the lens left as it was.
TEST(LensSession, TriangleStartsAndApplyLeavesIt) {
  Rig rig;
  ASSERT_TRUE(rig.core.connect());
  const LensTriangleResult t = rig.core.start_triangle(10.0, 18.0, 0.2);
  ASSERT_FALSE(t.error) << t.message;
  EXPECT_EQ(t.applied.frequency_mhz, 5000u);
  EXPECT_GT(t.origin_stamp_ns, 0u);
  EXPECT_TRUE(rig.core.triangle_running());
  EXPECT_TRUE(rig.lens.triangle().has_value());
  const LensApplyResult r = rig.core.apply(12.0);
  EXPECT_FALSE(r.error) << r.message;
  EXPECT_NEAR(r.applied_dpt, 12.0, LensDriver::kPowerResolutionDpt);
  EXPECT_FALSE(rig.core.triangle_running());
  EXPECT_FALSE(rig.lens.triangle().has_value());

  const LensTriangleResult bad = rig.core.start_triangle(10.0, 30.0, 0.2);
  ASSERT_TRUE(bad.error);
  EXPECT_EQ(*bad.error, LensErrorKind::out_of_range);
  EXPECT_NE(bad.message.find("triangle high"), std::string::npos) << bad.message;
  EXPECT_FALSE(rig.core.triangle_running());
  EXPECT_TRUE(rig.core.connected()) << "a refused swing does not drop the session";
}

}  // namespace
}  // namespace focusdepth
