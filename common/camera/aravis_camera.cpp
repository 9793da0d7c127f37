#include "camera/aravis_camera.hpp"

#include <arv.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>

#include "camera/frame_decoder.hpp"
#include "camera/frame_sequence_monitor.hpp"
#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// GError → CameraError naming the device and what was being done.
void check(GError* error, const std::string& device, const std::string& what) {
  if (error == nullptr) return;
  std::string message = "camera " + device + ": " + what + ": " + error->message;
  // GenICam's errors are the feature refusing the value (not an entry, out of range, not writable); the others
  // (ArvDeviceError: timeouts, protocol, transfer) are the device's.
  const bool refused = error->domain == arv_gc_error_quark();
  g_error_free(error);
  throw CameraError(message, refused ? CameraError::Kind::refused : CameraError::Kind::fault);
}

std::string or_empty(const char* s) { return s ? s : ""; }

// "serial:XXXX" → the Aravis id of the discovered camera with that serial; any other device string as it is.
std::string aravis_device_id(const std::string& device) {
  const std::string serial = device_serial(device);
  if (serial.empty()) return device;
  arv_update_device_list();
  std::string seen;
  for (unsigned int i = 0; i < arv_get_n_devices(); ++i) {
    const std::string id = or_empty(arv_get_device_id(i));
    const std::string nbr = or_empty(arv_get_device_serial_nbr(i));
    if (nbr == serial) return id;
    seen += (seen.empty() ? "" : ", ") + id + " (serial " + nbr + ", " + or_empty(arv_get_device_address(i)) + ")";
  }
  throw CameraError("camera " + device + ": no camera with serial " + serial + " found; discovery saw " +
                    (seen.empty() ? std::string("none") : seen));
}

}  // namespace

cv::Mat GrabbedFrame::image() const { return decode_frame(encoding, width, height, pixels.data(), pixels.size()); }

struct AravisCamera::Impl {
  CameraSettings settings;
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  bool acquiring = false;
  std::size_t payload = 0;
  ArvPixelFormat arv_format = 0;
  // GigE Vision 1.x block ids are 16 bit (wrap 65535 → 1); other transports report 64-bit ids.
  FrameSequenceMonitor sequence{0};
  StreamCounters counted;
  StreamCounters last_stream;  // the stream's statistics when it was last destroyed (stop), so they outlive it
  bool gige = false;
  int packet_size = 0;
  gulong control_lost_handler = 0;
  int timeouts_in_a_row = 0;
  std::atomic<bool> is_lost{false};
  mutable std::mutex lost_mutex;  // guards lost_why (the signal comes from Aravis' heartbeat thread)
  std::string lost_why;

  void mark_lost(const std::string& why) {
    std::lock_guard lock(lost_mutex);
    if (is_lost) return;
    lost_why = why;
    is_lost = true;
  }

  static void on_control_lost(ArvDevice*, gpointer self) {
    static_cast<Impl*>(self)->mark_lost("control lost (Aravis heartbeat)");
  }

  // The stream's own statistics (zero without a stream).
  StreamCounters stream_statistics() const {
    if (stream == nullptr) return last_stream;
    StreamCounters c;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(stream, &completed, &failures, &underruns);
    c.completed = completed;
    c.failures = failures;
    c.underruns = underruns;
    const guint n = arv_stream_get_n_infos(stream);
    for (guint i = 0; i < n; ++i) {
      if (arv_stream_get_info_type(stream, i) != G_TYPE_UINT64) continue;
      c.stream_info[or_empty(arv_stream_get_info_name(stream, i))] = arv_stream_get_info_uint64(stream, i);
    }
    if (ARV_IS_GV_STREAM(stream)) {
      guint64 resent = 0, missing = 0;
      arv_gv_stream_get_statistics(ARV_GV_STREAM(stream), &resent, &missing);
      c.resent_packets = resent;
      c.missing_packets = missing;
      if (auto it = c.stream_info.find("n_resend_requests"); it != c.stream_info.end()) c.resend_requests = it->second;
    }
    return c;
  }

  const std::string& dev() const { return settings.device; }

  void configure() {
    // Out-of-range values are refused by Aravis against the feature's bounds instead of silently clamped or accepted.
    arv_camera_set_range_check_policy(camera, ARV_RANGE_CHECK_POLICY_ENABLE);
    GError* e = nullptr;
    if (!is_camera_format(settings.pixel_format)) {
      throw CameraError("camera " + dev() + ": " + std::string(encoding_name(settings.pixel_format)) +
                            " is not a camera pixel format",
                        CameraError::Kind::refused);
    }
    const char* format = genicam_pixel_format(settings.pixel_format).data();
    arv_camera_set_pixel_format_from_string(camera, format, &e);
    check(e, dev(), std::string("set PixelFormat ") + format);
    configure_binning_and_region();
    if (arv_camera_is_exposure_time_available(camera, nullptr)) {
      arv_camera_set_exposure_time(camera, settings.exposure_us, &e);
      check(e, dev(), "set ExposureTime " + std::to_string(settings.exposure_us) + " us");
    }
    if (arv_camera_is_gain_available(camera, nullptr)) {
      arv_camera_set_gain(camera, settings.gain_db, &e);
      check(e, dev(), "set Gain " + std::to_string(settings.gain_db));
    } else if (settings.gain_db != 0.0) {
      throw CameraError(
          "camera " + dev() + ": gain_db " + std::to_string(settings.gain_db) + " asked, camera has no Gain",
          CameraError::Kind::refused);
    }
    arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
    check(e, dev(), "set AcquisitionMode Continuous");
    if (settings.trigger == TriggerMode::software) {
      if (!arv_camera_is_software_trigger_supported(camera, nullptr)) {
        throw CameraError("camera " + dev() + ": trigger software asked, camera has no software trigger",
                          CameraError::Kind::refused);
      }
      arv_camera_set_trigger(camera, "Software", &e);
      check(e, dev(), "set TriggerSource Software");
    } else if (settings.trigger == TriggerMode::hardware) {
      // TriggerSelector FrameStart, TriggerMode On, TriggerSource = the line.
      arv_camera_set_trigger(camera, settings.trigger_source.c_str(), &e);
      check(e, dev(), "set TriggerSource " + settings.trigger_source);
      if (settings.trigger_rising_edge) {
        const char* edge = *settings.trigger_rising_edge ? "RisingEdge" : "FallingEdge";
        arv_camera_set_string(camera, "TriggerActivation", edge, &e);
        check(e, dev(), std::string("set TriggerActivation ") + edge);
      }
    } else {
      arv_camera_clear_triggers(camera, &e);
      check(e, dev(), "clear triggers (free run)");
    }
    if (settings.frame_rate_hz) {
      if (!arv_camera_is_frame_rate_available(camera, nullptr)) {
        throw CameraError("camera " + dev() + ": frame_rate_hz asked, camera has no AcquisitionFrameRate",
                          CameraError::Kind::refused);
      }
      arv_camera_set_frame_rate(camera, *settings.frame_rate_hz, &e);
      check(e, dev(), "set AcquisitionFrameRate " + std::to_string(*settings.frame_rate_hz));
    }
    if (gige) configure_gige_stream();
    arv_format = arv_camera_get_pixel_format(camera, &e);
    check(e, dev(), "read PixelFormat back");
    payload = arv_camera_get_payload(camera, &e);
    check(e, dev(), "read PayloadSize");
    const std::size_t needed = frame_size_bytes(settings.pixel_format, static_cast<std::uint32_t>(settings.width),
                                                static_cast<std::uint32_t>(settings.height));
    if (payload < needed) {
      throw CameraError("camera " + dev() + ": payload " + std::to_string(payload) + " bytes is smaller than a " +
                        std::to_string(needed) + "-byte frame");
    }
    // USB3 Vision block ids are 64 bit; GigE Vision 1.x ids (and Aravis' fakes, which start at 65000 to catch
    // wrap bugs) are 16 bit.
    if (!arv_camera_is_uv_device(camera)) sequence = FrameSequenceMonitor(65536);
  }

  // Binning first: the region's bounds are in binned pixels, so a region valid at binning 1 may not be at binning 2.
  void configure_binning_and_region() {
    GError* e = nullptr;
    const int bx = settings.binning_x, by = settings.binning_y;
    const std::string binning = std::to_string(bx) + "x" + std::to_string(by);
    if (arv_camera_is_binning_available(camera, nullptr)) {
      arv_camera_set_binning(camera, bx, by, &e);
      check(e, dev(), "set binning " + binning);
    } else if (bx != 1 || by != 1) {
      throw CameraError("camera " + dev() + ": binning " + binning + " asked, camera has no binning",
                        CameraError::Kind::refused);
    }
    int sensor_w = 0, sensor_h = 0;
    arv_camera_get_sensor_size(camera, &sensor_w, &sensor_h, &e);
    check(e, dev(), "read the sensor size");
    const int max_w = sensor_w / bx, max_h = sensor_h / by;
    const std::string region = std::to_string(settings.width) + "x" + std::to_string(settings.height) + " at (" +
                               std::to_string(settings.offset_x) + "," + std::to_string(settings.offset_y) + ")";
    if (settings.offset_x + settings.width > max_w || settings.offset_y + settings.height > max_h) {
      throw CameraError("camera " + dev() + ": region " + region + " does not fit the sensor " +
                            std::to_string(sensor_w) + "x" + std::to_string(sensor_h) + " (" + std::to_string(max_w) +
                            "x" + std::to_string(max_h) + " at binning " + binning + ")",
                        CameraError::Kind::refused);
    }
    arv_camera_set_region(camera, settings.offset_x, settings.offset_y, settings.width, settings.height, &e);
    check(e, dev(), "set region " + region);
    int x = 0, y = 0, w = 0, h = 0;
    arv_camera_get_region(camera, &x, &y, &w, &h, &e);
    check(e, dev(), "read region back");
    if (x != settings.offset_x || y != settings.offset_y || w != settings.width || h != settings.height) {
      throw CameraError("camera " + dev() + ": asked for region " + region + ", camera set " + std::to_string(w) + "x" +
                            std::to_string(h) + " at (" + std::to_string(x) + "," + std::to_string(y) + ")",
                        CameraError::Kind::refused);
    }
  }

  // The packet size bounds the datagrams the camera sends: too large for the path and every frame is lost, too small
  // and the host handles more packets per frame than it needs to. Negotiation tests sizes with the camera's test
  // packets (GevSCPSFireTestPacket) and keeps the largest that arrives.
  void configure_gige_stream() {
    GError* e = nullptr;
    if (settings.packet_size) {
      arv_camera_gv_set_packet_size(camera, *settings.packet_size, &e);
      check(e, dev(), "set GevSCPSPacketSize " + std::to_string(*settings.packet_size));
    } else {
      arv_camera_gv_auto_packet_size(camera, &e);
      check(e, dev(), "negotiate the packet size (GevSCPSPacketSize)");
    }
    packet_size = static_cast<int>(arv_camera_gv_get_packet_size(camera, &e));
    check(e, dev(), "read GevSCPSPacketSize back");
    if (settings.packet_size && packet_size != *settings.packet_size) {
      throw CameraError("camera " + dev() + ": asked for packet size " + std::to_string(*settings.packet_size) +
                            ", camera set " + std::to_string(packet_size),
                        CameraError::Kind::refused);
    }
  }

  // One popped buffer → a frame, or nullopt (counted) when the buffer is not a whole image of the configured
  // format and region. Every buffer goes back to the stream's pool, whatever it held: one kept would shrink the
  // pool for good.
  std::optional<GrabbedFrame> take(ArvBuffer* buffer) {
    std::optional<GrabbedFrame> frame;
    if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) {
      ++counted.incomplete;
      arv_stream_push_buffer(stream, buffer);
      return frame;
    }
    // Complete, but not the image asked for: another payload, pixel format or size than configured and read back
    // (a camera reconfigured behind our back, a corrupt leader). Passed on, it would be a frame of the wrong
    // geometry in a sweep that says otherwise.
    if (arv_buffer_get_payload_type(buffer) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE ||
        arv_buffer_get_image_pixel_format(buffer) != arv_format ||
        arv_buffer_get_image_width(buffer) != settings.width ||
        arv_buffer_get_image_height(buffer) != settings.height) {
      ++counted.malformed;
      sequence.observe(arv_buffer_get_frame_id(buffer));  // it arrived: not a frame-id gap (`dropped`)
      arv_stream_push_buffer(stream, buffer);
      return frame;
    }
    GrabbedFrame f;
    f.encoding = settings.pixel_format;
    f.width = static_cast<std::uint32_t>(std::max(0, arv_buffer_get_image_width(buffer)));
    f.height = static_cast<std::uint32_t>(std::max(0, arv_buffer_get_image_height(buffer)));
    f.frame_id = arv_buffer_get_frame_id(buffer);
    f.camera_timestamp_ns = arv_buffer_get_timestamp(buffer);
    f.system_timestamp_ns = arv_buffer_get_system_timestamp(buffer);
    std::size_t size = 0;
    const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_data(buffer, &size));
    std::size_t expected = 0;
    try {
      expected = frame_size_bytes(f.encoding, f.width, f.height);
    } catch (const InputError&) {
      ++counted.malformed;  // cannot happen after the size check above, but a frame size must never throw here
      arv_stream_push_buffer(stream, buffer);
      return frame;
    }
    // Aravis' in-process fake reports a data size of 0: the image is there, sized by width × height.
    if (size == 0 && expected <= payload) size = expected;
    if (data == nullptr || size < expected) {
      ++counted.malformed;
      arv_stream_push_buffer(stream, buffer);
      return frame;
    }
    f.pixels.assign(data, data + expected);
    arv_stream_push_buffer(stream, buffer);
    f.dropped_before = sequence.observe(f.frame_id).dropped;
    ++counted.grabbed;
    frame = std::move(f);
    return frame;
  }
};

AravisCamera::AravisCamera(const CameraSettings& settings) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  GError* e = nullptr;
  const std::string id = aravis_device_id(settings.device);
  impl_->camera = arv_camera_new(id.c_str(), &e);
  if (e != nullptr || impl_->camera == nullptr) {
    if (impl_->camera) g_object_unref(impl_->camera);
    impl_->camera = nullptr;
    if (e == nullptr) throw CameraError("camera " + settings.device + ": not found");
    check(e, settings.device, "open");
  }
  impl_->gige = arv_camera_is_gv_device(impl_->camera);
  impl_->control_lost_handler = g_signal_connect(arv_camera_get_device(impl_->camera), "control-lost",
                                                 G_CALLBACK(Impl::on_control_lost), impl_.get());
  try {
    impl_->configure();
  } catch (...) {
    g_signal_handler_disconnect(arv_camera_get_device(impl_->camera), impl_->control_lost_handler);
    g_object_unref(impl_->camera);
    throw;
  }
}

AravisCamera::~AravisCamera() {
  stop();
  if (impl_->camera) {
    g_signal_handler_disconnect(arv_camera_get_device(impl_->camera), impl_->control_lost_handler);
    g_object_unref(impl_->camera);
  }
}

const CameraSettings& AravisCamera::settings() const { return impl_->settings; }

CameraInfo AravisCamera::info() const {
  CameraInfo i;
  ArvCamera* c = impl_->camera;
  i.vendor = or_empty(arv_camera_get_vendor_name(c, nullptr));
  i.model = or_empty(arv_camera_get_model_name(c, nullptr));
  i.serial = or_empty(arv_camera_get_device_serial_number(c, nullptr));
  i.device_id = or_empty(arv_camera_get_device_id(c, nullptr));
  arv_camera_get_sensor_size(c, &i.sensor_width, &i.sensor_height, nullptr);
  i.pixel_format = or_empty(arv_camera_get_pixel_format_as_string(c, nullptr));
  arv_camera_get_region(c, &i.offset_x, &i.offset_y, &i.width, &i.height, nullptr);
  if (arv_camera_is_binning_available(c, nullptr)) arv_camera_get_binning(c, &i.binning_x, &i.binning_y, nullptr);
  if (arv_camera_is_exposure_time_available(c, nullptr)) i.exposure_us = arv_camera_get_exposure_time(c, nullptr);
  if (arv_camera_is_frame_rate_available(c, nullptr)) i.frame_rate_hz = arv_camera_get_frame_rate(c, nullptr);
  i.trigger = std::string(trigger_mode_name(impl_->settings.trigger));
  if (impl_->settings.trigger != TriggerMode::free_run) {
    i.trigger_source = or_empty(arv_camera_get_string(c, "TriggerSource", nullptr));
  }
  if (impl_->settings.trigger == TriggerMode::hardware) {
    i.trigger_activation = or_empty(arv_camera_get_string(c, "TriggerActivation", nullptr));
  }
  i.gige = impl_->gige;
  i.packet_size = impl_->packet_size;
  i.packet_resend = impl_->gige && impl_->settings.packet_resend;
  return i;
}

void AravisCamera::start() {
  if (impl_->acquiring) return;
  GError* e = nullptr;
  if (impl_->stream == nullptr) {
    impl_->stream = arv_camera_create_stream(impl_->camera, nullptr, nullptr, &e);
    check(e, impl_->dev(), "create stream");
    if (impl_->stream == nullptr) throw CameraError("camera " + impl_->dev() + ": create stream failed");
    if (ARV_IS_GV_STREAM(impl_->stream)) {
      g_object_set(impl_->stream, "packet-resend",
                   impl_->settings.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER,
                   nullptr);
    }
    for (int i = 0; i < impl_->settings.buffer_count; ++i) {
      arv_stream_push_buffer(impl_->stream, arv_buffer_new(impl_->payload, nullptr));
    }
  }
  arv_camera_start_acquisition(impl_->camera, &e);
  check(e, impl_->dev(), "start acquisition");
  impl_->acquiring = true;
}

void AravisCamera::stop() {
  if (impl_->acquiring && !impl_->is_lost) {  // a lost camera would only make the command time out
    GError* e = nullptr;
    arv_camera_stop_acquisition(impl_->camera, &e);
    if (e) g_error_free(e);  // a camera gone away cannot be stopped; nothing left to do about it
  }
  impl_->acquiring = false;
  if (impl_->stream) {
    impl_->last_stream = impl_->stream_statistics();
    g_object_unref(impl_->stream);  // frees the queued buffers
    impl_->stream = nullptr;
  }
}

bool AravisCamera::running() const { return impl_->acquiring; }

void AravisCamera::software_trigger() {
  GError* e = nullptr;
  arv_camera_software_trigger(impl_->camera, &e);
  if (e != nullptr) impl_->mark_lost(std::string("software trigger failed: ") + e->message);
  check(e, impl_->dev(), "software trigger");
}

int AravisCamera::flush() {
  int flushed = 0;
  if (impl_->stream == nullptr) return flushed;
  while (ArvBuffer* b = arv_stream_try_pop_buffer(impl_->stream)) {
    // A whole frame thrown away on purpose is not a lost one: its id keeps the gap count honest.
    if (arv_buffer_get_status(b) == ARV_BUFFER_STATUS_SUCCESS) {
      impl_->sequence.observe(arv_buffer_get_frame_id(b));
      ++impl_->counted.flushed;
    }
    arv_stream_push_buffer(impl_->stream, b);
    ++flushed;
  }
  return flushed;
}

std::optional<GrabbedFrame> AravisCamera::grab(std::chrono::milliseconds timeout) {
  if (!impl_->acquiring) throw CameraError("camera " + impl_->dev() + ": grab before start");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    ArvBuffer* b = arv_stream_timeout_pop_buffer(impl_->stream, static_cast<guint64>(left.count()));
    if (b == nullptr) break;
    if (auto frame = impl_->take(b)) {
      impl_->timeouts_in_a_row = 0;
      return frame;
    }
  }
  ++impl_->counted.timeouts;
  if (++impl_->timeouts_in_a_row >= impl_->settings.lost_after_timeouts) {
    impl_->mark_lost(std::to_string(impl_->timeouts_in_a_row) + " grabs in a row without a frame");
  }
  return std::nullopt;
}

StreamCounters AravisCamera::counters() const {
  StreamCounters c = impl_->stream_statistics();
  c.grabbed = impl_->counted.grabbed;
  c.timeouts = impl_->counted.timeouts;
  c.incomplete = impl_->counted.incomplete;
  c.malformed = impl_->counted.malformed;
  c.flushed = impl_->counted.flushed;
  c.dropped = impl_->sequence.dropped();
  c.out_of_order = impl_->sequence.out_of_order();
  return c;
}

bool AravisCamera::lost() const { return impl_->is_lost; }

std::string AravisCamera::lost_reason() const {
  std::lock_guard lock(impl_->lost_mutex);
  return impl_->lost_why;
}

}  // namespace focusdepth
