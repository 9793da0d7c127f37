#include "depth/gauss/gauss_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "config/config_error.hpp"
#include "depth/plane_position.hpp"

namespace focusdepth {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::vector<double> checked(std::vector<double> d, int num_planes) {
  if (d.empty()) throw InputError("gauss fit: the sweep has no focus distances (the fit is in diopters)");
  if (num_planes < 3) {
    throw InputError("gauss fit: " + std::to_string(num_planes) + " planes, but a parabola has 3 parameters");
  }
  return d;
}

}  // namespace

GaussAccumulator::GaussAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m)
    : heisenberg_(fm_size, num_planes, checked(focus_distance_m, num_planes)) {
  for (double d : focus_distance_m) dpt_.push_back(1.0 / d);
  const auto [lo, hi] = std::minmax_element(dpt_.begin(), dpt_.end());
  x_centre_ = 0.5 * (*lo + *hi);
  x_half_ = 0.5 * (*hi - *lo);
  sums_.resize(8);
  reset();
}

void GaussAccumulator::reset() {
  heisenberg_.reset();
  for (auto& s : sums_) s = cv::Mat::zeros(heisenberg_.fm_size(), CV_64F);
}

void GaussAccumulator::add(int plane, const cv::Mat& fm, const cv::Mat& frame) {
  heisenberg_.add(plane, fm, frame);  // validates first
  const double x = (dpt_[static_cast<std::size_t>(plane - 1)] - x_centre_) / x_half_;
  const double xp[5] = {1, x, x * x, x * x * x, x * x * x * x};
  for (int r = 0; r < fm.rows; ++r) {
    const float* f = fm.ptr<float>(r);
    double* s[8];
    for (int j = 0; j < 8; ++j) s[j] = sums_[static_cast<std::size_t>(j)].ptr<double>(r);
    for (int c = 0; c < fm.cols; ++c) {
      if (!(f[c] > 0)) continue;  // weight FM² = 0: no contribution (and no log of 0)
      const double w = static_cast<double>(f[c]) * f[c], wl = w * std::log(static_cast<double>(f[c]));
      for (int j = 0; j < 5; ++j) s[j][c] += w * xp[j];
      for (int j = 0; j < 3; ++j) s[5 + j][c] += wl * xp[j];
    }
  }
}

DepthMap GaussAccumulator::finish(const DepthThreshold& threshold) const {
  if (heisenberg_.planes_received() < 3) {
    throw InputError("gauss fit: " + std::to_string(heisenberg_.planes_received()) +
                     " planes received, a parabola needs 3");
  }
  DepthMap out = heisenberg_.finish(DepthThreshold{}, true);
  const auto [lo, hi] = std::minmax_element(dpt_.begin(), dpt_.end());
  std::size_t known = 0;
  for (int r = 0; r < out.depth.rows; ++r) {
    const double* s[8];
    for (int j = 0; j < 8; ++j) s[j] = sums_[static_cast<std::size_t>(j)].ptr<double>(r);
    float* depth = out.depth.ptr<float>(r);
    float* conf = out.confidence.ptr<float>(r);
    float* peak = out.peak_index.ptr<float>(r);
    const float* s2 = out.sigma2.ptr<float>(r);
    for (int c = 0; c < out.depth.cols; ++c) {
      // Normal equations [S0 S1 S2; S1 S2 S3; S2 S3 S4]·(c0 c1 c2) = (T0 T1 T2), by Cramer's rule for c1, c2.
      const double a = s[0][c], b = s[1][c], e = s[2][c], f = s[3][c], g = s[4][c];
      const double t0 = s[5][c], t1 = s[6][c], t2 = s[7][c];
      const double det = a * (e * g - f * f) - b * (b * g - f * e) + e * (b * f - e * e);
      double d = std::numeric_limits<double>::quiet_NaN();
      if (std::abs(det) > 1e-300) {
        const double det1 = a * (t1 * g - f * t2) - t0 * (b * g - f * e) + e * (b * t2 - t1 * e);
        const double det2 = a * (e * t2 - t1 * f) - b * (b * t2 - t1 * e) + t0 * (b * f - e * e);
        const double c1 = det1 / det, c2 = det2 / det;
        const double u = x_centre_ + x_half_ * (-c1 / (2 * c2));
        if (c2 < 0 && u >= *lo && u <= *hi) d = 1.0 / u;
      }
      const bool keep = std::isfinite(d) && threshold.accepts(s2[c], d);
      if (std::isfinite(d)) {
        peak[c] = static_cast<float>(fractional_plane_index(dpt_, 1.0 / d));
      }
      depth[c] = keep ? static_cast<float>(d) : kNaN;
      if (!keep) conf[c] = 0.0f;
      known += keep;
    }
  }
  out.coverage = static_cast<double>(known) / static_cast<double>(out.depth.total());
  return out;
}

}  // namespace focusdepth
