#include "depth/focus_breathing.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace focusdepth {

double chief_ray_scale(double stop_m, double object_m, double power_dpt, double reference_power_dpt) {
  const auto chief = [&](double p) { return std::abs(object_m * (1.0 - stop_m * p) + stop_m); };
  return chief(reference_power_dpt) / chief(power_dpt);
}

double breathing_stop_m(const OpticsParams& optics) {
  return optics.stop_distance_mm.value_or(optics.lens_separation_mm) * 1e-3;
}

double breathing_scale(const TwoLensOptics& optics, double plane_m, double first_plane_m) {
  if (plane_m == first_plane_m) return 1.0;
  const double power = optics.focal_power_dpt(plane_m), first_power = optics.focal_power_dpt(first_plane_m);
  return chief_ray_scale(breathing_stop_m(optics.params()), plane_m, power, first_power);
}

FocusBreathingCorrection::FocusBreathingCorrection(const std::optional<OpticsParams>& optics,
                                                   const std::vector<double>& distances_m, cv::Size fm_size, int stride,
                                                   cv::Size frame_size)
    : fm_size_(fm_size) {
  if (!optics || !optics->breathing || distances_m.empty()) return;
  if (stride < 1 || fm_size.width < 1 || fm_size.height < 1)
    throw std::invalid_argument("FocusBreathingCorrection: empty measure grid or stride < 1");
  if (frame_size.empty()) frame_size = cv::Size(fm_size.width * stride, fm_size.height * stride);
  center_px_ = optics->optical_center_px ? cv::Point2d((*optics->optical_center_px)[0], (*optics->optical_center_px)[1])
                                         : cv::Point2d((frame_size.width - 1) / 2.0, (frame_size.height - 1) / 2.0);
  const double half_cell = (stride - 1) / 2.0;
  center_grid_ = cv::Point2d((center_px_.x - half_cell) / stride, (center_px_.y - half_cell) / stride);
  const TwoLensOptics lens(*optics);
  scale_.reserve(distances_m.size());
  for (double d : distances_m) scale_.push_back(breathing_scale(lens, d, distances_m.front()));
}

double FocusBreathingCorrection::scale(int plane) const {
  if (scale_.empty() || plane < 1 || plane > static_cast<int>(scale_.size())) return 1.0;
  return scale_[static_cast<std::size_t>(plane - 1)];
}

const cv::Mat& FocusBreathingCorrection::measure(int plane, const cv::Mat& fm) {
  if (fm.type() != CV_32FC1 || fm.size() != fm_size_) return fm;
  return warp(plane, fm, center_grid_, fm_out_);
}

const cv::Mat& FocusBreathingCorrection::frame(int plane, const cv::Mat& frame) {
  const int depth = frame.depth();
  if (frame.empty() || frame.channels() != 1 || (depth != CV_8U && depth != CV_16U && depth != CV_32F)) return frame;
  return warp(plane, frame, center_px_, frame_out_);
}

const cv::Mat& FocusBreathingCorrection::warp(int plane, const cv::Mat& in, cv::Point2d c, cv::Mat& out) const {
  const double g = scale(plane);
  if (g == 1.0) return in;
  // Output → input: x_in = g·x_out + (1 − g)·c, the scale about the optical centre.
  const cv::Matx23d to_frame(g, 0, (1 - g) * c.x, 0, g, (1 - g) * c.y);
  cv::warpAffine(in, out, to_frame, in.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace focusdepth
