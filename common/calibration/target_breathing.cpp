#include "calibration/target_breathing.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "config/config_error.hpp"
#include "depth/focus_breathing.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {
namespace {

constexpr double kSmoothingPx = 1.5;    // both frames before ECC: a defocused frame against a sharp one
constexpr double kMinScaleSpan = 2e-3;  // below this the frames' ρ are registration noise, not a law
constexpr std::size_t kMinFrames = 4;
constexpr double kMaxNonSimilarity = 0.01;  // |a00 − a11|, |a01| + |a10| of a registration that is a scale
constexpr double kMaxScaleChange = 0.1;     // between frames near focus: 3 % for optics B over 12 px of blur

cv::Mat smoothed_float(const cv::Mat& frame) {
  cv::Mat f, out;
  frame.convertTo(f, CV_32F);
  cv::GaussianBlur(f, out, cv::Size(), kSmoothingPx);
  return out;
}

double sharpness(const cv::Mat& frame, const cv::Mat& mask) {
  cv::Mat f, lap;
  frame.convertTo(f, CV_32F);
  cv::Laplacian(f, lap, CV_32F);
  return cv::mean(lap.mul(lap), mask)[0];
}

// x_k = ρ·x_r + t inside the mask, or nothing when ECC does not converge.
std::optional<cv::Matx23f> register_to(const cv::Mat& reference, const cv::Mat& frame, const cv::Mat& mask) {
  cv::Mat warp = cv::Mat::eye(2, 3, CV_32F);
  try {
    cv::findTransformECC(reference, frame, warp, cv::MOTION_AFFINE,
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6), mask, 5);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  return cv::Matx23f(warp);
}

}  // namespace

BreathingLaw BreathingLaw::from_optics(const OpticsParams& optics, cv::Size frame_size) {
  BreathingLaw law;
  law.center_px = optics.optical_center_px ? cv::Point2d((*optics.optical_center_px)[0], (*optics.optical_center_px)[1])
                                           : cv::Point2d((frame_size.width - 1) / 2.0, (frame_size.height - 1) / 2.0);
  law.stop_m = breathing_stop_m(optics);
  law.beta_dpt = TwoLensOptics(optics).beta_dpt();
  return law;
}

double BreathingLaw::scale(double object_m, double power_dpt) const {
  return chief_ray_scale(stop_m, object_m, power_dpt, beta_dpt + 1.0 / object_m);
}

cv::Mat BreathingLaw::to_focus_geometry(const cv::Mat& frame, double object_m, double power_dpt) const {
  const double g = scale(object_m, power_dpt);
  // Output → input: x_in = g·x_out + (1 − g)·c, as FocusBreathingCorrection warps.
  const cv::Matx23d to_frame(g, 0, (1 - g) * center_px.x, 0, g, (1 - g) * center_px.y);
  cv::Mat out;
  cv::warpAffine(frame, out, to_frame, frame.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

std::vector<BreathingFrame> register_target_frames(const std::vector<cv::Mat>& frames,
                                                   const std::vector<double>& power_dpt, double object_m,
                                                   const cv::Mat& mask, std::size_t sweep, double min_sharpness) {
  std::vector<BreathingFrame> out;
  if (frames.empty() || frames.size() != power_dpt.size()) return out;
  std::vector<double> sharp;
  for (const cv::Mat& f : frames) sharp.push_back(sharpness(f, mask));
  const std::size_t r = static_cast<std::size_t>(std::max_element(sharp.begin(), sharp.end()) - sharp.begin());
  const cv::Mat reference = smoothed_float(frames[r]);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k == r || !(sharp[k] >= min_sharpness * sharp[r])) continue;
    const auto w = register_to(reference, smoothed_float(frames[k]), mask);
    if (!w) continue;
    const cv::Matx23f& a = *w;
    // A scale about a point is all breathing does; anything else is ECC locked onto the wrong square of the target's
    // periodic pattern (measured: a 0.8 m board in a 100 px rectangle came back at scale 2.4).
    if (std::abs(a(0, 0) - a(1, 1)) > kMaxNonSimilarity || std::abs(a(0, 1)) + std::abs(a(1, 0)) > kMaxNonSimilarity ||
        std::abs(0.5 * (a(0, 0) + a(1, 1)) - 1.0) > kMaxScaleChange)
      continue;
    BreathingFrame b;
    b.sweep = sweep;
    b.object_m = object_m;
    b.power_dpt = power_dpt[k];
    b.reference_power_dpt = power_dpt[r];
    b.scale = 0.5 * (a(0, 0) + a(1, 1));
    b.shift_px = cv::Point2d(a(0, 2), a(1, 2));
    out.push_back(b);
  }
  return out;
}

BreathingMeasurement fit_breathing(const std::vector<BreathingFrame>& frames) {
  BreathingMeasurement m;
  m.frames = frames.size();
  for (const BreathingFrame& f : frames) m.scale_span = std::max(m.scale_span, std::abs(f.scale - 1.0));
  if (frames.size() < kMinFrames || m.scale_span < kMinScaleSpan) {
    throw InputError("breathing: " + std::to_string(frames.size()) +
                     " target frames registered, largest scale change " + std::to_string(100.0 * m.scale_span) +
                     " %: the targets do not breathe measurably (at least " + std::to_string(kMinFrames) +
                     " frames and " + std::to_string(100.0 * kMinScaleSpan) + " % needed)");
  }
  // ρ − 1 = D_s·a, a = ρ·P − P_r + (1 − ρ)/o.
  double saa = 0, sab = 0, sww = 0;
  cv::Point2d swt;
  for (const BreathingFrame& f : frames) {
    const double a = f.scale * f.power_dpt - f.reference_power_dpt + (1.0 - f.scale) / f.object_m;
    saa += a * a;
    sab += a * (f.scale - 1.0);
    const double w = 1.0 - f.scale;
    sww += w * w;
    swt += w * f.shift_px;
  }
  m.stop_m = sab / saa;
  m.center_px = swt / sww;
  double see = 0, srr = 0;
  cv::Point2d stt;
  for (const BreathingFrame& f : frames) {
    const double a = f.scale * f.power_dpt - f.reference_power_dpt + (1.0 - f.scale) / f.object_m;
    const double e = (f.scale - 1.0) - m.stop_m * a;
    see += e * e;
    const double r = f.scale - chief_ray_scale(m.stop_m, f.object_m, f.power_dpt, f.reference_power_dpt);
    srr += r * r;
    const cv::Point2d t = f.shift_px - (1.0 - f.scale) * m.center_px;
    stt += cv::Point2d(t.x * t.x, t.y * t.y);
  }
  const double dof = static_cast<double>(frames.size()) - 1.0;
  m.stop_stderr_m = std::sqrt(see / dof / saa);
  m.center_stderr_px = cv::Point2d(std::sqrt(stt.x / dof / sww), std::sqrt(stt.y / dof / sww));
  m.scale_rms = std::sqrt(srr / static_cast<double>(frames.size()));
  if (!(m.stop_m > 0) || !std::isfinite(m.stop_m)) {
    throw InputError("breathing: the measured stop distance " + std::to_string(m.stop_m * 1e3) +
                     " mm is not positive: the target's scale does not follow the two-lens law");
  }
  return m;
}

}  // namespace focusdepth
