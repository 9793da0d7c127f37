#include "camera/camera_settings.hpp"

#include <gtest/gtest.h>

namespace focusdepth {
namespace {

CameraSettings parse(const std::string& yaml) {
  YamlSection s = YamlSection::from_string(yaml, "cam.yaml");
  return CameraSettings::from_yaml(s);
}

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraSettings, DefaultsAndFullBlock) {
  CameraSettings d = parse("{}");
  EXPECT_EQ(d.device, "127.0.0.1");
  EXPECT_EQ(d.pixel_format, PixelEncoding::mono8);
  EXPECT_EQ(d.trigger, TriggerMode::software);
  CameraSettings s = parse(
      "device: 192.168.5.20\npixel_format: MONO12\nwidth: 320\nheight: 240\nexposure_us: 500\ngain_db: 3\n"
      "frame_rate_hz: 750\ntrigger: free_run\nbuffer_count: 16\ntimeout_ms: 200\n");
  EXPECT_EQ(s.device, "192.168.5.20");
  EXPECT_EQ(s.pixel_format, PixelEncoding::mono12);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 240);
  EXPECT_DOUBLE_EQ(s.exposure_us, 500);
  EXPECT_DOUBLE_EQ(s.gain_db, 3);
  ASSERT_TRUE(s.frame_rate_hz);
  EXPECT_DOUBLE_EQ(*s.frame_rate_hz, 750);
  EXPECT_EQ(s.trigger, TriggerMode::free_run);
  EXPECT_EQ(s.buffer_count, 16);
  EXPECT_EQ(s.timeout_ms, 200);
}

TEST(CameraSettings, GigeStreamAndReopenKeys) {
  CameraSettings d = parse("{}");
  EXPECT_FALSE(d.packet_size);  // negotiated
  EXPECT_TRUE(d.packet_resend);
  EXPECT_EQ(d.lost_after_timeouts, 3);
  CameraSettings s = parse(
      "packet_size: 1400\npacket_resend: false\nlost_after_timeouts: 5\nreopen_period_ms: 100\n"
      "reopen_max_period_ms: 800\n");
  ASSERT_TRUE(s.packet_size);
  EXPECT_EQ(*s.packet_size, 1400);
  EXPECT_FALSE(s.packet_resend);
  EXPECT_EQ(s.lost_after_timeouts, 5);
  EXPECT_EQ(s.reopen_period_ms, 100);
  EXPECT_EQ(s.reopen_max_period_ms, 800);
  EXPECT_NE(error_of("packet_size: 100\n").find("packet_size"), std::string::npos);
  EXPECT_NE(error_of("packet_resend: sometimes\n").find("packet_resend"), std::string::npos);
  EXPECT_NE(error_of("lost_after_timeouts: 0\n").find("lost_after_timeouts"), std::string::npos);
  EXPECT_NE(error_of("reopen_period_ms: 500\nreopen_max_period_ms: 200\n").find("must be >= reopen_period_ms"),
            std::string::npos);
}

TEST(CameraSettings, ErrorsNameTheKey) {
  EXPECT_NE(error_of("pixel_format: RGB8\n").find("pixel_format"), std::string::npos);
  EXPECT_NE(error_of("pixel_format: RGB8\n").find("RGB8"), std::string::npos);
  EXPECT_NE(error_of("pixel_format: MONO32F\n").find("not a camera pixel format"), std::string::npos);
  EXPECT_NE(error_of("width: 0\n").find("width"), std::string::npos);
  EXPECT_NE(error_of("trigger: hardware\n").find("trigger"), std::string::npos);
  EXPECT_NE(error_of("trigger: free_run\n").find("free_run needs frame_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("exposure: 5\n").find("exposure"), std::string::npos);  // unknown key
  EXPECT_NE(error_of("device: ''\n").find("device"), std::string::npos);
  EXPECT_NE(error_of("buffer_count: 0\n").find("buffer_count"), std::string::npos);
}

}  // namespace
}  // namespace focusdepth
