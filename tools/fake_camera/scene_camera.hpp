#pragma once
// The fake camera's picture source: the core simulator's rendering of a scene, focused where the lens's current
// focal power puts the focal plane (eq. 3.11 inverted), at the scene time of the exposure. The lens is followed
// from another thread (the LensCommand and LensState subscriptions) and read by the frame thread.
//
// Why LensCommand too: acquisition triggers the moment it has the LensState, and this camera learns that LensState
// over the same DDS at about the same moment; a real camera sees the lens itself. So a LensCommand marks the lens
// as moving, and a frame exposed while it moves waits (at most lens_wait) for the matching LensState, as the
// real frame would show the lens where it settled.
//
// Continuous sweep: while lens_control runs the triangle (its LensState carries the waveform), each frame is
// rendered at the waveform's mean power over its own exposure (TriangleSweep::frame_power, times in system-clock
// seconds), and no frame waits for the lens. The lens follows the drive set_lens_lag() seconds late (default 0).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

#include "lens/emulated_lens_optics.hpp"
#include "lens/triangle_sweep.hpp"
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

  void set_focal_power(double power_dpt);
  double focal_power() const;
  // A LensCommand for (sweep, plane) was sent: the lens is moving until its LensState (lens_state) comes.
  void lens_commanded(std::uint32_t sweep_id, std::uint32_t plane_index);
  // The LensState of (sweep, plane): the applied power (nullopt: the lens did not move, e.g. an error).
  void lens_state(std::uint32_t sweep_id, std::uint32_t plane_index, std::optional<double> applied_power_dpt);
  void set_lens_wait(std::chrono::milliseconds wait) { lens_wait_ = wait; }
  // The triangle the lens runs now (origin in system-clock seconds), or nullopt: back to following lens_state.
  void set_waveform(std::optional<TriangleSweep> waveform);
  void set_lens_lag(double lag_s) { lens_lag_s_ = lag_s; }
  // Stepped drive: read the emulated lens's power at each exposure from this channel (lens/emulated_lens_optics.hpp)
  // instead of LensState, whenever the channel has a state and the lens is not running its triangle.
  void set_lens_optics_source(const std::string& path);
  std::uint64_t frames_from_lens_optics() const { return frames_from_lens_optics_.load(); }
  std::uint64_t frames_while_moving() const { return frames_while_moving_.load(); }
  // The focal plane of a focal power. At or below β (focus at or past infinity) the plane is kFarPlane_m: the
  // renderer needs a finite plane, and beyond that distance nothing in a scene changes.
  double plane_for_power_m(double power_dpt) const;
  static constexpr double kFarPlane_m = 1.0e4;

  // The scene's fastest approach speed (m/s, >= 0): the simulated vehicle's speed toward the obstacles.
  double approach_speed_mps() const;

  // The scene time of a frame exposed now (starts the clock on the first call for since_first_frame).
  double scene_time_s(std::chrono::steady_clock::time_point now);

  // The next frame at the current focal power (after waiting for a moving lens) and scene time: CV_8U.
  cv::Mat next_frame(std::chrono::steady_clock::time_point now);
  // The same, for an exposure of exposure_s starting at exposure_start_s (system clock, seconds since the epoch):
  // the time a running waveform is evaluated at.
  cv::Mat next_frame(std::chrono::steady_clock::time_point now, double exposure_start_s, double exposure_s);

  // Writes `frame` into a width × height camera buffer of `bits_per_pixel` (8, 10, 12 or 16; wider samples are
  // little-endian 16-bit containers, scaled to their bit depth). Resized when the client asked for another size.
  static void write_buffer(const cv::Mat& frame, int width, int height, int bits_per_pixel, std::uint8_t* data);

  std::uint64_t frames() const { return frames_.load(); }

 private:
  SweepRenderer renderer_;
  SceneClock clock_;
  std::optional<std::uint64_t> fixed_seed_;
  mutable std::mutex lens_mutex_;  // guards power_dpt_, moving_
  std::condition_variable lens_settled_;
  double power_dpt_;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> moving_;
  std::optional<TriangleSweep> waveform_;  // guarded by lens_mutex_
  double lens_lag_s_ = 0.0;  // the command whose LensState is awaited
  std::chrono::milliseconds lens_wait_{100};
  std::atomic<std::uint64_t> frames_{0};
  std::unique_ptr<EmulatedLensOpticsReader> lens_optics_;  // used by the frame thread only
  std::atomic<std::uint64_t> frames_from_lens_optics_{0};
  std::atomic<std::uint64_t> frames_while_moving_{0};  // exposed after the wait, with the lens still moving
  std::optional<std::chrono::steady_clock::time_point> origin_;
};

}  // namespace focusdepth
