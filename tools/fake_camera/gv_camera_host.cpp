#include "fake_camera/gv_camera_host.hpp"

#include <arv.h>

#include <chrono>
#include <cstring>
#include <iostream>

#include "config/config_error.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

int significant_bits_of(ArvPixelFormat format) {
  switch (format) {
    case ARV_PIXEL_FORMAT_MONO_10: return 10;
    case ARV_PIXEL_FORMAT_MONO_12: return 12;
    default: return static_cast<int>(ARV_PIXEL_FORMAT_BIT_PER_PIXEL(format));
  }
}

// The fill-pattern callback, with the fake camera's fill mutex held.
void fill_pattern(ArvBuffer* buffer, void* host, guint32 exposure_us, guint32, ArvPixelFormat format) {
  const int width = arv_buffer_get_image_width(buffer);
  const int height = arv_buffer_get_image_height(buffer);
  std::size_t size = 0;  // not used: the fake sizes the buffer for width × height before calling
  auto* data = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &size)));
  if (data == nullptr || width <= 0 || height <= 0) return;
  // The exposure starts now: its system-clock stamp goes out as the frame's camera timestamp (a camera whose clock
  // is synchronised to the host's, as with PTP), the time a continuous sweep takes each frame's focal power from.
  const std::uint64_t start_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
  static_cast<GvCameraHost*>(host)->render_into(data, width, height, significant_bits_of(format), start_ns,
                                                exposure_us * 1e-6);
  arv_buffer_set_timestamp(buffer, start_ns);
  static_cast<GvCameraHost*>(host)->after_fill();
}

}  // namespace

GvCameraHost::GvCameraHost(SceneCamera& source, const std::string& address, const std::string& serial,
                           double trigger_frequency_hz, int malformed_every)
    : source_(source), malformed_every_(malformed_every) {
  camera_ = arv_gv_fake_camera_new(address.c_str(), serial.c_str());
  if (camera_ == nullptr || !arv_gv_fake_camera_is_running(camera_)) {
    if (camera_) g_object_unref(camera_);
    throw InputError("fake_camera: cannot serve a GigE Vision camera on " + address);
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(camera_);
  // The client's default region is the scene's image; it may still ask for another (the frames are then resized).
  const cv::Size size = source_.image_size();
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<guint32>(size.width));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, static_cast<guint32>(size.height));
  arv_fake_camera_set_trigger_frequency(fake, trigger_frequency_hz);
  arv_fake_camera_set_fill_pattern(fake, &fill_pattern, this);
}

GvCameraHost::~GvCameraHost() {
  if (camera_ == nullptr) return;
  // Back to Aravis' own pattern before the source goes away: a frame in flight must not call into a dead object.
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(camera_), nullptr, nullptr);
  g_object_unref(camera_);
}

void GvCameraHost::after_fill() noexcept {
  if (malformed_every_ <= 0 || camera_ == nullptr) return;
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(camera_);
  if (restore_width_ != 0) {  // the frame just filled was the malformed one
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, restore_width_);
    restore_width_ = 0;
    ++malformed_sent_;
    return;
  }
  if (++frames_filled_ % static_cast<std::uint64_t>(malformed_every_) != 0) return;
  guint32 width = 0;
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, &width);
  if (width <= 16) return;
  restore_width_ = width;
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, width - 16);
}

void GvCameraHost::render_into(std::uint8_t* data, int width, int height, int bits, std::uint64_t exposure_start_ns,
                               double exposure_s) noexcept {
  try {
    const cv::Mat frame =
        source_.next_frame(std::chrono::steady_clock::now(), static_cast<double>(exposure_start_ns) * 1e-9, exposure_s);
    SceneCamera::write_buffer(frame, width, height, bits, data);
  } catch (const std::exception& e) {
    // The frame goes out black, and the error is said once per hundred frames.
    std::memset(data, 0, static_cast<std::size_t>(width) * height * (bits > 8 ? 2 : 1));
    if (fill_errors_++ % 100 == 0) log_error("fake_camera: frame not rendered: ", e.what());
  }
}

}  // namespace focusdepth
