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

TEST(CameraSettings, RegionOffsetAndBinning) {
  CameraSettings d = parse("{}");
  EXPECT_EQ(d.offset_x, 0);
  EXPECT_EQ(d.offset_y, 0);
  EXPECT_EQ(d.binning_x, 1);
  EXPECT_EQ(d.binning_y, 1);
  CameraSettings s = parse("offset_x: 16\noffset_y: 8\nbinning_x: 2\nbinning_y: 4\n");
  EXPECT_EQ(s.offset_x, 16);
  EXPECT_EQ(s.offset_y, 8);
  EXPECT_EQ(s.binning_x, 2);
  EXPECT_EQ(s.binning_y, 4);
  EXPECT_NE(error_of("offset_x: -1\n").find("offset_x"), std::string::npos);
  EXPECT_NE(error_of("offset_y: 16384\n").find("offset_y"), std::string::npos);
  EXPECT_NE(error_of("binning_x: 0\n").find("binning_x"), std::string::npos);
  EXPECT_NE(error_of("binning_y: 17\n").find("binning_y"), std::string::npos);
  EXPECT_NE(error_of("binning: 2\n").find("binning"), std::string::npos);  // unknown key
}

TEST(CameraSettings, HardwareTrigger) {
  CameraSettings d = parse("trigger: hardware\n");
  EXPECT_EQ(d.trigger, TriggerMode::hardware);
  EXPECT_EQ(d.trigger_source, "Line0");
  EXPECT_FALSE(d.trigger_rising_edge);  // the camera's own activation
  CameraSettings s = parse("trigger: hardware\ntrigger_source: Line1\ntrigger_activation: falling\n");
  EXPECT_EQ(s.trigger_source, "Line1");
  ASSERT_TRUE(s.trigger_rising_edge);
  EXPECT_FALSE(*s.trigger_rising_edge);
  EXPECT_TRUE(*parse("trigger: hardware\ntrigger_activation: rising\n").trigger_rising_edge);
  EXPECT_EQ(trigger_mode_name(TriggerMode::hardware), "hardware");
  EXPECT_NE(error_of("trigger: hardware\ntrigger_activation: both\n").find("trigger_activation"), std::string::npos);
  EXPECT_NE(error_of("trigger: hardware\ntrigger_source: 'Line 1'\n").find("trigger_source"), std::string::npos);
  EXPECT_NE(error_of("trigger: hardware\ntrigger_source: ''\n").find("trigger_source"), std::string::npos);
  EXPECT_NE(error_of("trigger_source: Line1\n").find("only with trigger: hardware"), std::string::npos);
  EXPECT_NE(error_of("trigger_activation: rising\n").find("trigger_activation"), std::string::npos);
}

TEST(CameraSettings, DeviceBySerial) {
  EXPECT_EQ(parse("device: serial:ARV01\n").device, "serial:ARV01");
  EXPECT_EQ(device_serial("serial:ARV01"), "ARV01");
  EXPECT_EQ(device_serial("127.0.0.1"), "");
  EXPECT_EQ(device_serial("Aravis-Fake-GV01"), "");
  EXPECT_NE(error_of("device: 'serial:'\n").find("serial number"), std::string::npos);
}

TEST(CameraSettings, ErrorsNameTheKey) {
  EXPECT_NE(error_of("pixel_format: RGB8\n").find("pixel_format"), std::string::npos);
  EXPECT_NE(error_of("pixel_format: RGB8\n").find("RGB8"), std::string::npos);
  EXPECT_NE(error_of("pixel_format: MONO32F\n").find("not a camera pixel format"), std::string::npos);
  EXPECT_NE(error_of("width: 0\n").find("width"), std::string::npos);
  EXPECT_NE(error_of("trigger: external\n").find("trigger"), std::string::npos);
  EXPECT_NE(error_of("trigger: free_run\n").find("free_run needs frame_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("exposure: 5\n").find("exposure"), std::string::npos);  // unknown key
  EXPECT_NE(error_of("device: ''\n").find("device"), std::string::npos);
  EXPECT_NE(error_of("buffer_count: 0\n").find("buffer_count"), std::string::npos);
}

}  // namespace
}  // namespace focusdepth
