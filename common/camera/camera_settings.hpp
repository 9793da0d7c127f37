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
  hardware,  // one frame per edge on an input line (trigger_source): an external sync fires the exposure
};

// A device of the form "serial:XXXX": opened by discovery (which broadcasts on every interface) of the camera whose
// serial number is XXXX. The serial, or empty for any other device string.
std::string device_serial(const std::string& device);

struct CameraSettings {
  // An Aravis device id ("Aravis-Fake-GV01"), an IP address ("127.0.0.1") or "serial:XXXX". An address is opened
  // directly; an id that is not an address, and a serial, make Aravis run discovery, which broadcasts on every
  // interface.
  std::string device = "127.0.0.1";
  PixelEncoding pixel_format = PixelEncoding::mono8;
  int width = 640;
  int height = 480;
  int offset_x = 0;  // ROI origin on the sensor, in (binned) pixels
  int offset_y = 0;
  int binning_x = 1;  // sensor pixels summed per image pixel (BinningHorizontal / BinningVertical); set before the ROI
  int binning_y = 1;
  double exposure_us = 1000.0;
  double gain_db = 0.0;
  std::optional<double> frame_rate_hz;  // absent: leave the camera's own; free_run needs it
  TriggerMode trigger = TriggerMode::software;
  std::string trigger_source = "Line0";        // hardware: the GenICam TriggerSource (Line0, Line1, ...)
  std::optional<bool> trigger_rising_edge;    // hardware: TriggerActivation RisingEdge / FallingEdge; absent: leave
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

  // Keys: device, pixel_format (MONO8 | MONO10 | MONO12 | MONO16 | BAYER_RG8 | ... | BAYER_BG8), width, height,
  // offset_x, offset_y (0..16383), binning_x, binning_y (1..16), exposure_us, gain_db, frame_rate_hz,
  // trigger (software | free_run | hardware), trigger_source (a line name, hardware only), trigger_activation
  // (rising | falling, hardware only), buffer_count, timeout_ms, packet_size (576..16384),
  // packet_resend (bool), lost_after_timeouts, reopen_period_ms, reopen_max_period_ms (>= reopen_period_ms).
  // Range-checked; calls section.finish().
  static CameraSettings from_yaml(YamlSection& section);
};

std::string_view trigger_mode_name(TriggerMode t);

}  // namespace focusdepth
