#include "focusdepth/eval/eval_metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace focusdepth {

RoiStats roi_stats(const cv::Mat& depth, const cv::Mat& mask, double truth) {
  if (depth.type() != CV_32FC1 || mask.type() != CV_8UC1 || depth.size() != mask.size())
    throw std::invalid_argument("roi_stats: need a CV_32F depth and a CV_8U mask of the same size");
  RoiStats s;
  double sum = 0, sum2 = 0;
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (!m[c]) continue;
      ++s.pixels;
      if (!std::isfinite(d[c])) continue;
      ++s.known;
      sum += d[c];
      sum2 += static_cast<double>(d[c]) * d[c];
    }
  }
  if (s.pixels) s.coverage = static_cast<double>(s.known) / static_cast<double>(s.pixels);
  if (s.known) {
    const double n = static_cast<double>(s.known);
    s.mean = sum / n;
    s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
    s.error = std::abs(s.mean - truth) / truth;
  }
  return s;
}

cv::Mat mask_where_equal(const cv::Mat& gt, double value, double tolerance) {
  if (gt.type() != CV_32FC1) throw std::invalid_argument("mask_where_equal: need a CV_32F map");
  cv::Mat m(gt.size(), CV_8U);
  for (int r = 0; r < gt.rows; ++r) {
    const float* g = gt.ptr<float>(r);
    std::uint8_t* o = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < gt.cols; ++c) o[c] = std::abs(g[c] - value) <= tolerance ? 255 : 0;  // NaN compares false
  }
  return m;
}

Agreement agreement(const cv::Mat& estimate, const cv::Mat& truth) {
  if (estimate.type() != CV_32FC1 || truth.type() != CV_32FC1 || estimate.size() != truth.size())
    throw std::invalid_argument("agreement: need two CV_32F maps of the same size");
  // Sums for the mean, covariance and squared error (doubles: 10^5–10^6 terms).
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, see = 0;
  std::size_t truth_known = 0;
  for (int r = 0; r < truth.rows; ++r) {
    const float* e = estimate.ptr<float>(r);
    const float* t = truth.ptr<float>(r);
    for (int c = 0; c < truth.cols; ++c) {
      if (!std::isfinite(t[c])) continue;
      ++truth_known;
      if (!std::isfinite(e[c])) continue;
      const double x = e[c], y = t[c];
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      syy += y * y;
      sxy += x * y;
      see += (x - y) * (x - y);
    }
  }
  Agreement a;
  a.compared = static_cast<std::size_t>(n);
  if (truth_known) a.coverage = n / static_cast<double>(truth_known);
  if (n < 2) return a;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  a.rmse = std::sqrt(see / n);
  if (vx > 0 && vy > 0) a.correlation = cxy / std::sqrt(vx * vy);
  // Residual of the least-squares line y = a x + b: Σ(y − ŷ)² = vy − cxy²/vx (vx = 0: the best fit is the mean).
  const double residual = vx > 0 ? vy - cxy * cxy / vx : vy;
  a.affine_rmse = std::sqrt(std::max(0.0, residual) / n);
  return a;
}

}  // namespace focusdepth
