#include "fake_camera/scene_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace focusdepth {

SceneCamera::SceneCamera(SweepRenderer renderer, SceneClock clock, std::optional<std::uint64_t> fixed_seed)
    : renderer_(std::move(renderer)), clock_(clock), fixed_seed_(fixed_seed), power_dpt_(renderer_.optics().beta_dpt()) {
  // Until a lens says otherwise: relaxed at β, the focus at infinity.
  if (clock_ == SceneClock::since_start) origin_ = std::chrono::steady_clock::now();
}

void SceneCamera::set_focal_power(double power_dpt) {
  std::lock_guard lock(lens_mutex_);
  power_dpt_ = power_dpt;
}

double SceneCamera::focal_power() const {
  std::lock_guard lock(lens_mutex_);
  return power_dpt_;
}

void SceneCamera::lens_commanded(std::uint32_t sweep_id, std::uint32_t plane_index) {
  std::lock_guard lock(lens_mutex_);
  moving_ = std::make_pair(sweep_id, plane_index);
}

void SceneCamera::lens_state(std::uint32_t sweep_id, std::uint32_t plane_index, std::optional<double> applied) {
  {
    std::lock_guard lock(lens_mutex_);
    if (applied) power_dpt_ = *applied;
    if (moving_ == std::make_pair(sweep_id, plane_index)) moving_.reset();
  }
  lens_settled_.notify_all();
}

double SceneCamera::plane_for_power_m(double power_dpt) const {
  if (!std::isfinite(power_dpt) || power_dpt <= renderer_.optics().beta_dpt()) return kFarPlane_m;
  return std::min(renderer_.optics().plane_for_focal_power_m(power_dpt), kFarPlane_m);
}

double SceneCamera::approach_speed_mps() const {
  double speed = 0.0;
  for (const SceneLayer& layer : renderer_.scene().layers) speed = std::max(speed, layer.approach_speed_mps);
  return speed;
}

double SceneCamera::scene_time_s(std::chrono::steady_clock::time_point now) {
  if (!origin_) origin_ = now;
  return std::chrono::duration<double>(now - *origin_).count();
}

void SceneCamera::set_lens_optics_source(const std::string& path) {
  lens_optics_ = std::make_unique<EmulatedLensOpticsReader>(path);
}

void SceneCamera::set_waveform(std::optional<TriangleSweep> waveform) {
  {
    std::lock_guard lock(lens_mutex_);
    waveform_ = std::move(waveform);
    moving_.reset();
  }
  lens_settled_.notify_all();
}

cv::Mat SceneCamera::next_frame(std::chrono::steady_clock::time_point now) {
  const double system_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return next_frame(now, system_s, 0.0);
}

cv::Mat SceneCamera::next_frame(std::chrono::steady_clock::time_point now, double exposure_start_s,
                                double exposure_s) {
  const std::uint64_t n = frames_.fetch_add(1);
  const double t = scene_time_s(now);
  double power = 0;
  {
    std::unique_lock lock(lens_mutex_);
    if (waveform_) {
      power = waveform_->frame_power(exposure_start_s, exposure_s, lens_lag_s_);
    } else if (const std::optional<EmulatedLensOptics> optics = lens_optics_ ? lens_optics_->read() : std::nullopt;
               optics && !optics->waveform) {
      power = optics->power_at(now);  // where the lens is at the exposure, whatever DDS has delivered
      ++frames_from_lens_optics_;
    } else {
      if (!lens_settled_.wait_for(lock, lens_wait_, [this] { return !moving_; })) ++frames_while_moving_;
      power = power_dpt_;
    }
  }
  return renderer_.render(plane_for_power_m(power), fixed_seed_.value_or(n), t);
}

void SceneCamera::write_buffer(const cv::Mat& frame, int width, int height, int bits_per_pixel, std::uint8_t* data) {
  cv::Mat sized = frame;
  if (frame.cols != width || frame.rows != height) cv::resize(frame, sized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  if (bits_per_pixel <= 8) {
    for (int y = 0; y < height; ++y) std::memcpy(data + static_cast<std::size_t>(y) * width, sized.ptr(y), width);
    return;
  }
  if (bits_per_pixel > 16) throw std::invalid_argument("fake camera: no " + std::to_string(bits_per_pixel) + "-bit output");
  // 8-bit full scale → the container's full scale (255 → 2^bits − 1).
  const double scale = static_cast<double>((1 << bits_per_pixel) - 1) / 255.0;
  cv::Mat wide(height, width, CV_16UC1, data);  // convertTo writes into it: same size and type, no reallocation
  sized.convertTo(wide, CV_16U, scale);
}

}  // namespace focusdepth
