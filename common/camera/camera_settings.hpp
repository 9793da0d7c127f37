#pragma once
// The `camera:` block of a deployment: which camera, and how acquisition drives it.
#include <optional>
#include <string>

#include "camera/pixel_encoding.hpp"
#include "config/yaml_section.hpp"

namespace focusdepth {

enum class TriggerMode {
  software,  // one frame per software trigger: what a focal sweep needs (the frame must follow the lens settling)
  free_run,  // the camera streams at frame_rate_hz
};

struct CameraSettings {
  // An Aravis device id ("Aravis-Fake-GV01") or an IP address ("127.0.0.1"). An address is opened directly; an id that
  // is not an address makes Aravis run discovery, which broadcasts on every interface.
  std::string device = "127.0.0.1";
  PixelEncoding pixel_format = PixelEncoding::mono8;
  int width = 640;
  int height = 480;
  double exposure_us = 1000.0;
  double gain_db = 0.0;
  std::optional<double> frame_rate_hz;  // absent: leave the camera's own; free_run needs it
  TriggerMode trigger = TriggerMode::software;
  int buffer_count = 8;                 // stream buffers queued ahead
  int timeout_ms = 1000;                // grab timeout: no frame in this time = a late frame

  // Keys: device, pixel_format (MONO8 | MONO10 | MONO12 | MONO16 | BAYER_RG8 | ... | BAYER_BG8), width, height, exposure_us, gain_db,
  // frame_rate_hz, trigger (software | free_run), buffer_count, timeout_ms. Range-checked; calls section.finish().
  static CameraSettings from_yaml(YamlSection& section);
};

std::string_view trigger_mode_name(TriggerMode t);

}  // namespace focusdepth
