#pragma once
// A GenICam camera (GigE Vision or USB3 Vision) driven through Aravis 0.8: open, configure, stream into a ring of
// buffers, software trigger, grab with a timeout, and count what went wrong (frame-id gaps, timeouts, incomplete
// buffers, and the stream's own statistics). For GigE Vision, the stream packet size is set or negotiated and
// packet resend switched on or off. A camera that vanishes is seen (lost()); the owner then destroys this object and
// opens a new one when the camera is back. Single-threaded: one thread calls everything (Aravis' "control-lost"
// signal, from its heartbeat thread, only sets a flag).
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/camera_settings.hpp"
#include "camera/pixel_encoding.hpp"
#include "camera/stream_counters.hpp"
#include "config/config_error.hpp"

namespace focusdepth {

// The camera could not be opened or configured, or stopped answering: the message names the device and the feature.
// A fault of the device (absent, silent, failing: exit 3), or a setting it refuses (a region beyond its sensor, a
// feature or value it does not have: the configuration's fault for this camera, exit 2 as bad input).
class CameraError : public DeviceError {
 public:
  enum class Kind { fault, refused };
  explicit CameraError(const std::string& message, Kind kind = Kind::fault) : DeviceError(message), kind_(kind) {}
  Kind kind() const { return kind_; }
  ExitStatus exit_status() const override { return kind_ == Kind::refused ? kExitBadInput : kExitDeviceFault; }

 private:
  Kind kind_;
};

struct GrabbedFrame {
  std::vector<std::uint8_t> pixels;  // the bytes exactly as the camera sent them (validated by decode_frame)
  PixelEncoding encoding = PixelEncoding::mono8;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t frame_id = 0;             // the camera's id: arbitrary start, GigE Vision 1.x wraps at 65535
  std::uint64_t camera_timestamp_ns = 0;  // the camera's clock
  std::uint64_t system_timestamp_ns = 0;  // host system clock when the buffer completed
  std::uint64_t dropped_before = 0;       // frames missing (by frame id) between the previous grab and this one

  cv::Mat image() const;  // decode_frame of the pixels: a view for MONO*, luminance for BAYER_*
};


struct CameraInfo {
  std::string vendor, model, serial, device_id;
  int sensor_width = 0, sensor_height = 0;
  std::string pixel_format;  // as the camera reports it (GenICam name)
  int width = 0, height = 0;
  int offset_x = 0, offset_y = 0;
  int binning_x = 1, binning_y = 1;  // 1x1 also for a camera without binning
  double exposure_us = 0, frame_rate_hz = 0;
  std::string trigger;             // trigger_mode_name
  std::string trigger_source;      // the camera's TriggerSource (software, hardware); empty for free_run
  std::string trigger_activation;  // the camera's TriggerActivation (hardware); else empty
  bool gige = false;      // a GigE Vision device (the packet settings below apply)
  int packet_size = 0;    // GigE: bytes per stream packet in use (configured or negotiated); else 0
  bool packet_resend = false;  // GigE: missing packets are asked for again
};

class AravisCamera {
 public:
  // Opens settings.device ("serial:XXXX" by discovery) and applies pixel format, binning, region (offset and size),
  // exposure, gain, frame rate, trigger (software, free run, or a hardware line) and, for a GigE
  // Vision device, the packet size (arv_camera_gv_set_packet_size, or arv_camera_gv_auto_packet_size when none is
  // configured).
  // Throws CameraError naming the device and the feature that failed.
  explicit AravisCamera(const CameraSettings& settings);
  ~AravisCamera();
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  const CameraSettings& settings() const;
  CameraInfo info() const;

  void start();  // stream with settings.buffer_count buffers, acquisition started
  void stop();   // idempotent; the destructor calls it
  bool running() const;

  // A failure means the control channel is gone: the camera is then lost() too.
  void software_trigger();
  // Drops frames already waiting (e.g. a late frame of the previous plane), so the next grab is the next exposure.
  // Returns the buffers dropped; whole frames among them count as flushed, not as frame-id gaps.
  int flush();
  // The next complete frame, or nullopt when none arrived within the timeout (counted in timeouts).
  std::optional<GrabbedFrame> grab(std::chrono::milliseconds timeout);
  std::optional<GrabbedFrame> grab() { return grab(std::chrono::milliseconds(settings().timeout_ms)); }

  // The stream's statistics are those of the current (or last stopped) stream; the rest count since construction.
  StreamCounters counters() const;

  // The camera vanished: Aravis reported the control channel lost, a trigger failed, or settings.lost_after_timeouts
  // grabs in a row brought no frame. Once lost, always lost: stop() then sends nothing more to it.
  bool lost() const;
  std::string lost_reason() const;  // empty while not lost

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace focusdepth
