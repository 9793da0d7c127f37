#include "camera/camera_settings.hpp"

namespace focusdepth {

std::string_view trigger_mode_name(TriggerMode t) { return t == TriggerMode::software ? "software" : "free_run"; }

CameraSettings CameraSettings::from_yaml(YamlSection& section) {
  CameraSettings s;
  s.device = section.get<std::string>("device", s.device);
  if (s.device.empty()) section.fail("device", "must not be empty");
  const std::string format = section.get<std::string>("pixel_format", std::string(encoding_name(s.pixel_format)));
  try {
    s.pixel_format = parse_pixel_encoding(format);
  } catch (const InputError& e) {
    section.fail("pixel_format", e.what());
  }
  if (!is_camera_format(s.pixel_format)) section.fail("pixel_format", format + " is not a camera pixel format");
  s.width = section.get<int>("width", s.width, {1, 16384});
  s.height = section.get<int>("height", s.height, {1, 16384});
  s.exposure_us = section.get<double>("exposure_us", s.exposure_us, {1.0, 10.0e6});
  s.gain_db = section.get<double>("gain_db", s.gain_db, {0.0, 48.0});
  s.frame_rate_hz = section.optional<double>("frame_rate_hz", {0.1, 100000.0});
  s.trigger = section.choice("trigger", {"software", "free_run"}, "software") == "software" ? TriggerMode::software
                                                                                           : TriggerMode::free_run;
  if (s.trigger == TriggerMode::free_run && !s.frame_rate_hz) {
    section.fail("trigger", "free_run needs frame_rate_hz");
  }
  s.buffer_count = section.get<int>("buffer_count", s.buffer_count, {1, 256});
  s.timeout_ms = section.get<int>("timeout_ms", s.timeout_ms, {1, 60000});
  section.finish();
  return s;
}

}  // namespace focusdepth
