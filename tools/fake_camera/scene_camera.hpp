#pragma once
// The fake camera's picture source: the core simulator's rendering of a scene, focused where the lens's current
// focal power puts the focal plane (eq. 3.11 inverted), at the scene time of the exposure. The lens power is set
// from another thread (the LensState subscription) and read by the frame thread, hence the atomics.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

#include "sim/sweep_renderer.hpp"

namespace focusdepth {

enum class SceneClock {
  since_start,        // scene time = wall time since the camera started serving
  since_first_frame,  // scene time = wall time since the first frame was exposed (a run starts when acquisition does)
};

class SceneCamera {
 public:
  // fixed_seed: every frame uses the same noise seed (reproducible frames, for tests); else frame n uses seed n.
  SceneCamera(SweepRenderer renderer, SceneClock clock, std::optional<std::uint64_t> fixed_seed = std::nullopt);

  const SweepRenderer& renderer() const { return renderer_; }
  cv::Size image_size() const { return renderer_.image_size(); }

  void set_focal_power(double power_dpt) { power_dpt_.store(power_dpt); }
  double focal_power() const { return power_dpt_.load(); }
  // The focal plane of a focal power. At or below β (focus at or past infinity) the plane is kFarPlane_m: the
  // renderer needs a finite plane, and beyond that distance nothing in a scene changes.
  double plane_for_power_m(double power_dpt) const;
  static constexpr double kFarPlane_m = 1.0e4;

  // The scene's fastest approach speed (m/s, >= 0): the simulated vehicle's speed toward the obstacles.
  double approach_speed_mps() const;

  // The scene time of a frame exposed now (starts the clock on the first call for since_first_frame).
  double scene_time_s(std::chrono::steady_clock::time_point now);

  // The next frame at the current focal power and scene time: CV_8U of image_size().
  cv::Mat next_frame(std::chrono::steady_clock::time_point now);

  // Writes `frame` into a width × height camera buffer of `bits_per_pixel` (8, 10, 12 or 16; wider samples are
  // little-endian 16-bit containers, scaled to their bit depth). Resized when the client asked for another size.
  static void write_buffer(const cv::Mat& frame, int width, int height, int bits_per_pixel, std::uint8_t* data);

  std::uint64_t frames() const { return frames_.load(); }

 private:
  SweepRenderer renderer_;
  SceneClock clock_;
  std::optional<std::uint64_t> fixed_seed_;
  std::atomic<double> power_dpt_;
  std::atomic<std::uint64_t> frames_{0};
  std::optional<std::chrono::steady_clock::time_point> origin_;
};

}  // namespace focusdepth
