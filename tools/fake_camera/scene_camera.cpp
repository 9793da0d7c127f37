#include "scene_camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace focusdepth {

SceneCamera::SceneCamera(SweepRenderer renderer, SceneClock clock, std::optional<std::uint64_t> fixed_seed)
    : renderer_(std::move(renderer)), clock_(clock), fixed_seed_(fixed_seed), power_dpt_(renderer_.optics().beta_dpt()) {
  if (clock_ == SceneClock::since_start) origin_ = std::chrono::steady_clock::now();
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

cv::Mat SceneCamera::next_frame(std::chrono::steady_clock::time_point now) {
  const std::uint64_t n = frames_.fetch_add(1);
  const double t = scene_time_s(now);
  return renderer_.render(plane_for_power_m(focal_power()), fixed_seed_.value_or(n), t);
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
