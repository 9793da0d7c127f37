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

  // GigE Vision stream (a USB3 Vision device has neither: both are skipped for it).
  std::optional<int> packet_size;  // bytes per stream packet; absent: negotiated (the largest the path carries)
  bool packet_resend = true;       // ask the camera again for a packet that did not arrive

  // A camera that vanishes: the control channel lost (Aravis "control-lost"), a failed trigger, or this many grabs
  // in a row without a frame. It is then reopened every reopen_period_ms, doubling up to reopen_max_period_ms.
  int lost_after_timeouts = 3;
  int reopen_period_ms = 200;
  int reopen_max_period_ms = 5000;

  // Keys: device, pixel_format (MONO8 | MONO10 | MONO12 | MONO16 | BAYER_RG8 | ... | BAYER_BG8), width, height, exposure_us, gain_db,
  // frame_rate_hz, trigger (software | free_run), buffer_count, timeout_ms, packet_size (576..16384),
  // packet_resend (bool), lost_after_timeouts, reopen_period_ms, reopen_max_period_ms (>= reopen_period_ms).
  // Range-checked; calls section.finish().
  static CameraSettings from_yaml(YamlSection& section);
};

std::string_view trigger_mode_name(TriggerMode t);

}  // namespace focusdepth
