#include "camera/camera_settings.hpp"

#include <algorithm>
#include <cctype>

namespace focusdepth {

std::string_view trigger_mode_name(TriggerMode t) {
  switch (t) {
    case TriggerMode::software: return "software";
    case TriggerMode::free_run: return "free_run";
    case TriggerMode::hardware: return "hardware";
  }
  return "?";
}

std::string device_serial(const std::string& device) {
  constexpr std::string_view prefix = "serial:";
  return device.starts_with(prefix) ? device.substr(prefix.size()) : std::string();
}

CameraSettings CameraSettings::from_yaml(YamlSection& section) {
  CameraSettings s;
  s.device = section.get<std::string>("device", s.device);
  if (s.device.empty()) section.fail("device", "must not be empty");
  if (s.device.starts_with("serial:") && device_serial(s.device).empty()) {
    section.fail("device", "serial: needs the serial number (serial:XXXX)");
  }
  const std::string format = section.get<std::string>("pixel_format", std::string(encoding_name(s.pixel_format)));
  try {
    s.pixel_format = parse_pixel_encoding(format);
  } catch (const InputError& e) {
    section.fail("pixel_format", e.what());
  }
  if (!is_camera_format(s.pixel_format)) section.fail("pixel_format", format + " is not a camera pixel format");
  s.width = section.get<int>("width", s.width, {1, 16384});
  s.height = section.get<int>("height", s.height, {1, 16384});
  s.offset_x = section.get<int>("offset_x", s.offset_x, {0, 16383});
  s.offset_y = section.get<int>("offset_y", s.offset_y, {0, 16383});
  s.binning_x = section.get<int>("binning_x", s.binning_x, {1, 16});
  s.binning_y = section.get<int>("binning_y", s.binning_y, {1, 16});
  s.exposure_us = section.get<double>("exposure_us", s.exposure_us, {1.0, 10.0e6});
  s.gain_db = section.get<double>("gain_db", s.gain_db, {0.0, 48.0});
  s.frame_rate_hz = section.optional<double>("frame_rate_hz", {0.1, 100000.0});
  const std::string trigger = section.choice("trigger", {"software", "free_run", "hardware"}, "software");
  s.trigger = trigger == "software" ? TriggerMode::software
              : trigger == "free_run" ? TriggerMode::free_run
                                      : TriggerMode::hardware;
  if (s.trigger != TriggerMode::hardware) {
    for (const char* key : {"trigger_source", "trigger_activation"}) {
      if (section.has(key)) section.fail(key, "only with trigger: hardware (trigger is " + trigger + ")");
    }
  }
  s.trigger_source = section.get<std::string>("trigger_source", s.trigger_source);
  const bool valid_name = !s.trigger_source.empty() && std::all_of(s.trigger_source.begin(), s.trigger_source.end(),
                                                                   [](unsigned char c) { return std::isalnum(c) || c == '_'; });
  if (!valid_name) section.fail("trigger_source", "'" + s.trigger_source + "' is not a GenICam line name (Line0, Line1, ...)");
  if (section.has("trigger_activation")) {
    s.trigger_rising_edge = section.choice("trigger_activation", {"rising", "falling"}, "rising") == "rising";
  }
  if (s.trigger == TriggerMode::free_run && !s.frame_rate_hz) {
    section.fail("trigger", "free_run needs frame_rate_hz");
  }
  s.buffer_count = section.get<int>("buffer_count", s.buffer_count, {1, 256});
  s.timeout_ms = section.get<int>("timeout_ms", s.timeout_ms, {1, 60000});
  // 576 is the smallest datagram every IPv4 path must carry; 16384 is above any jumbo frame a NIC offers.
  s.packet_size = section.optional<int>("packet_size", {576, 16384});
  s.packet_resend = section.get<bool>("packet_resend", s.packet_resend);
  s.lost_after_timeouts = section.get<int>("lost_after_timeouts", s.lost_after_timeouts, {1, 1000});
  s.reopen_period_ms = section.get<int>("reopen_period_ms", s.reopen_period_ms, {10, 600000});
  s.reopen_max_period_ms = section.get<int>("reopen_max_period_ms", s.reopen_max_period_ms, {10, 600000});
  if (s.reopen_max_period_ms < s.reopen_period_ms) {
    section.fail("reopen_max_period_ms", "must be >= reopen_period_ms (" + std::to_string(s.reopen_period_ms) + ")");
  }
  section.finish();
  return s;
}

}  // namespace focusdepth
