#pragma once
// A GigE Vision camera served on one interface address by Aravis' fake-camera API, whose pixels come from a
// SceneCamera (set through arv_fake_camera_set_fill_pattern). Any GigE Vision client opens it by that address.
#include <cstdint>
#include <string>

#include "scene_camera.hpp"

typedef struct _ArvGvFakeCamera ArvGvFakeCamera;

namespace focusdepth {

class GvCameraHost {
 public:
  // Starts serving at once; throws InputError when the address cannot be served.
  GvCameraHost(SceneCamera& source, const std::string& address, const std::string& serial, double trigger_frequency_hz);
  ~GvCameraHost();  // stops serving
  GvCameraHost(const GvCameraHost&) = delete;
  GvCameraHost& operator=(const GvCameraHost&) = delete;

  std::uint64_t fill_errors() const { return fill_errors_; }

  // Aravis' frame thread: the next frame into a width × height buffer of `bits` per pixel. Never throws.
  // Renders the frame of an exposure starting at exposure_start_ns (system clock) and lasting exposure_s.
  void render_into(std::uint8_t* data, int width, int height, int bits, std::uint64_t exposure_start_ns,
                   double exposure_s) noexcept;

 private:
  SceneCamera& source_;
  ArvGvFakeCamera* camera_ = nullptr;
  std::uint64_t fill_errors_ = 0;  // frame thread only
};

}  // namespace focusdepth
