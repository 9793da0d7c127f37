// LensSession::check_link: between commands a lost link drops the session with a not_connected error naming the
// device, and the next apply() reconnects by itself once the device is back.
#include <gtest/gtest.h>

#include "lens/emulated_lens_transport.hpp"
#include "lens/lens_session.hpp"

namespace focusdepth {
namespace {

// An emulated lens behind a "cable" the test can pull.
class CabledTransport : public EmulatedLensTransport {
 public:
  CabledTransport(EmulatedLens& lens, const bool& plugged) : EmulatedLensTransport(lens), plugged_(plugged) {}
  bool link_up() const override { return plugged_; }

 private:
  const bool& plugged_;
};

TEST(LinkWatch, LossIsReportedBetweenCommandsAndTheSessionComesBack) {
  EmulatedLensConfig lens_cfg;
  lens_cfg.settle = std::chrono::microseconds(0);
  EmulatedLens lens(lens_cfg);
  bool plugged = true;
  int opens = 0;
  LensSessionOptions cfg;
  cfg.device = "cabled";
  cfg.settle_time_s = 0;
  LensSession core(
      cfg,
      [&](const std::string&) -> std::unique_ptr<LensTransport> {
        ++opens;
        if (!plugged) throw LensError(LensErrorKind::not_connected, "lens cabled: cannot open");
        return std::make_unique<CabledTransport>(lens, plugged);
      },
      [](std::chrono::duration<double>) {});
  ASSERT_TRUE(core.connect());
  EXPECT_TRUE(core.check_link());

  plugged = false;
  EXPECT_FALSE(core.check_link());
  EXPECT_FALSE(core.connected());
  EXPECT_EQ(core.last_error_kind(), LensErrorKind::not_connected);
  EXPECT_NE(core.last_error().find("lens emulated: link lost"), std::string::npos) << core.last_error();
  EXPECT_FALSE(core.check_link());  // no session: nothing more to report, nothing reopened
  EXPECT_EQ(opens, 1);

  plugged = true;
  const LensApplyResult r = core.apply(12.0);
  EXPECT_FALSE(r.error) << r.message;
  EXPECT_EQ(opens, 2);
  EXPECT_TRUE(core.check_link());
}

}  // namespace
}  // namespace focusdepth
