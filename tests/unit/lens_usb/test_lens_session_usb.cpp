// LensSession over the libusb transport (the factory `device: usb` resolves to): a pulled cable is reported
// as not_connected, never as an applied focal power, and the session comes back by itself when the device returns.
#include <gtest/gtest.h>

#include <cmath>

#include "lens/lens_discovery.hpp"
#include "lens/lens_session.hpp"
#include "usb_lens_testbed.hpp"

namespace focusdepth {
namespace {

TEST(LensControlOverUsb, PulledCableIsReportedAndTheSessionReturnsWithTheDevice) {
  UsbLensTestbed bed;
  LensSessionOptions config;
  config.device = "usb";
  config.settle_time_s = 0.006;
  config.reply_timeout_s = 0.05;
  LensSession core(config, [](const std::string& device) { return open_lens_transport(device); });
  ASSERT_TRUE(core.connect()) << core.last_error();

  LensApplyResult r = core.apply(12.0);
  ASSERT_FALSE(r.error) << r.message;
  EXPECT_TRUE(r.settled);

  bed.unplug();
  r = core.apply(13.0);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::not_connected);
  EXPECT_TRUE(std::isnan(r.applied_dpt));
  EXPECT_NE(r.message.find("device unplugged"), std::string::npos) << r.message;
  EXPECT_FALSE(core.connected());  // the session was dropped: the next use starts with a handshake

  r = core.apply(13.0);  // still unplugged: the reconnect attempt says so
  ASSERT_TRUE(r.error);
  EXPECT_EQ(*r.error, LensErrorKind::not_connected);
  EXPECT_NE(r.message.find("no device 03eb:2018"), std::string::npos) << r.message;

  bed.replug();
  r = core.apply(13.0);
  ASSERT_FALSE(r.error) << r.message;
  EXPECT_NEAR(r.applied_dpt, 13.0, LensDriver::kPowerResolutionDpt);
  EXPECT_NEAR(bed.applied_power_dpt(), 13.0, LensDriver::kPowerResolutionDpt);
  EXPECT_EQ(bed.record().detached, (std::vector<int>{0, 1, 0, 1}));  // cdc_acm was detached again after replug
}

// Between commands lens_control polls check_link(): over USB an idle lens that is unplugged is noticed that way
// too, without waiting for the next LensCommand to fail.
TEST(LensControlOverUsb, IdleLensUnpluggedIsNoticedByTheLinkCheck) {
  UsbLensTestbed bed;
  LensSessionOptions config;
  config.device = "usb";
  config.reply_timeout_s = 0.05;
  LensSession core(config, [](const std::string& device) { return open_lens_transport(device); });
  ASSERT_TRUE(core.connect()) << core.last_error();
  const std::size_t written = bed.record().bulk_out.size();
  EXPECT_TRUE(core.check_link());
  bed.unplug();
  EXPECT_FALSE(core.check_link());
  EXPECT_FALSE(core.connected());
  EXPECT_NE(core.last_error().find("link lost"), std::string::npos) << core.last_error();
  EXPECT_EQ(bed.record().bulk_out.size(), written) << "the link check sent bytes to the lens";
}

}  // namespace
}  // namespace focusdepth
