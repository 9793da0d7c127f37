#pragma once
// A GigE Vision camera served on one interface address by Aravis' fake-camera API, whose pixels come from a
// SceneCamera (set through arv_fake_camera_set_fill_pattern). Any GigE Vision client opens it by that address.
#include <atomic>
#include <cstdint>
#include <string>

#include "fake_camera/scene_camera.hpp"

typedef struct _ArvGvFakeCamera ArvGvFakeCamera;

namespace focusdepth {

class GvCameraHost {
 public:
  // Starts serving at once; throws InputError when the address cannot be served. malformed_every > 0: after every
  // N frames one goes out 16 px narrower than the client's region (a camera whose buffer header disagrees with its
  // configuration), so that a client's handling of such buffers can be tested over the real stream.
  GvCameraHost(SceneCamera& source, const std::string& address, const std::string& serial, double trigger_frequency_hz,
               int malformed_every = 0);
  ~GvCameraHost();  // stops serving
  GvCameraHost(const GvCameraHost&) = delete;
  GvCameraHost& operator=(const GvCameraHost&) = delete;

  std::uint64_t fill_errors() const { return fill_errors_; }
  std::uint64_t malformed_sent() const { return malformed_sent_; }

  // Aravis' frame thread: the next frame into a width × height buffer of `bits` per pixel. Never throws.
  // Renders the frame of an exposure starting at exposure_start_ns (system clock) and lasting exposure_s.
  void render_into(std::uint8_t* data, int width, int height, int bits, std::uint64_t exposure_start_ns,
                   double exposure_s) noexcept;
  // Aravis' frame thread, after each frame is filled: sets the next frame's width (the fake reads its Width
  // register per frame) to inject or end a malformed frame.
  void after_fill() noexcept;

 private:
  SceneCamera& source_;
  ArvGvFakeCamera* camera_ = nullptr;
  std::uint64_t fill_errors_ = 0;  // frame thread only
  int malformed_every_ = 0;
  std::uint64_t frames_filled_ = 0;  // frame thread only
  std::uint32_t restore_width_ = 0;  // frame thread only: the client's width, while a glitch is out
  std::atomic<std::uint64_t> malformed_sent_{0};
};

}  // namespace focusdepth
