#pragma once
// VWC written from its definitions alone, in double, for tests to hold the optimised code to: pywt's dwt2 as its
// formula, eqs. 2.11-2.13 evaluated literally per window, bilinear resampling as output_grid.hpp defines it.
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <span>

#include "focus/dwt2.hpp"
#include "focus/focus_measure.hpp"

namespace focusdepth::reference {

inline int mirror(int i, int n) {  // pywt 'symmetric', period 2n
  int m = i % (2 * n);
  if (m < 0) m += 2 * n;
  return m >= n ? 2 * n - 1 - m : m;
}

// out[o] = sum_j f[j] x[2o + 1 - j] along one axis (axis 1: along the rows, 0: down the columns).
inline cv::Mat filter_decimate(const cv::Mat& x, std::span<const double> f, int axis) {
  const int n = axis == 1 ? x.cols : x.rows;
  const int len = (n + static_cast<int>(f.size()) - 1) / 2;
  cv::Mat out = axis == 1 ? cv::Mat(x.rows, len, CV_64F) : cv::Mat(len, x.cols, CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      double s = 0;
      for (std::size_t j = 0; j < f.size(); ++j) {
        const int o = axis == 1 ? c : r;
        const int i = mirror(2 * o + 1 - static_cast<int>(j), n);
        s += f[j] * (axis == 1 ? x.at<double>(r, i) : x.at<double>(i, c));
      }
      out.at<double>(r, c) = s;
    }
  return out;
}

struct Bands {
  cv::Mat approx, horizontal, vertical, diagonal;  // pixel-aligned (dwt2.hpp), CV_64F
};

inline Bands reference_aligned_dwt(const cv::Mat& x, Wavelet w) {
  const WaveletFilters f = wavelet_filters(w);
  const cv::Mat lo = filter_decimate(x, f.dec_lo, 1), hi = filter_decimate(x, f.dec_hi, 1);
  const AlignedOffsets off = aligned_offsets(w);
  const int rows = (x.rows + 1) / 2, cols = (x.cols + 1) / 2;
  auto cut = [&](const cv::Mat& m, int r, int c) { return m(cv::Rect(c, r, cols, rows)).clone(); };
  return {cut(filter_decimate(lo, f.dec_lo, 0), off.low, off.low), cut(filter_decimate(lo, f.dec_hi, 0), off.high, off.low),
          cut(filter_decimate(hi, f.dec_lo, 0), off.low, off.high),
          cut(filter_decimate(hi, f.dec_hi, 0), off.high, off.high)};
}

// Eqs. 2.11–2.13: per sample, the summed variances of the detail bands over the clipped k x k window.
inline cv::Mat reference_level(const Bands& b, int k) {
  const cv::Mat* bands[] = {&b.horizontal, &b.vertical, &b.diagonal};
  cv::Mat fm(b.horizontal.size(), CV_64F);
  for (int a = 0; a < fm.rows; ++a)
    for (int c = 0; c < fm.cols; ++c) {
      const int r0 = std::max(0, a - (k - 1) / 2), r1 = std::min(fm.rows - 1, a + k / 2);
      const int c0 = std::max(0, c - (k - 1) / 2), c1 = std::min(fm.cols - 1, c + k / 2);
      const double n = double(r1 - r0 + 1) * (c1 - c0 + 1);
      double total = 0;
      for (const cv::Mat* band : bands) {
        double mu = 0;
        for (int r = r0; r <= r1; ++r)
          for (int cc = c0; cc <= c1; ++cc) mu += band->at<double>(r, cc);
        mu /= n;
        for (int r = r0; r <= r1; ++r)
          for (int cc = c0; cc <= c1; ++cc) total += std::pow(band->at<double>(r, cc) - mu, 2);
      }
      fm.at<double>(a, c) = total / n;
    }
  return fm;
}

// Bilinear at positions (i*stride + (stride-1)/2 - origin) / step, clamped to the ends (output_grid.hpp).
inline cv::Mat reference_resample(const cv::Mat& native, cv::Size out, double step, double origin, int stride) {
  auto tap = [&](int i, int n, int& i0, int& i1, double& f) {
    const double u = std::clamp((i * stride + (stride - 1) / 2.0 - origin) / step, 0.0, double(n - 1));
    i0 = int(std::floor(u));
    i1 = std::min(i0 + 1, n - 1);
    f = u - i0;
  };
  cv::Mat o(out, CV_64F);
  for (int r = 0; r < out.height; ++r)
    for (int c = 0; c < out.width; ++c) {
      int r0, r1, c0, c1;
      double fr, fc;
      tap(r, native.rows, r0, r1, fr);
      tap(c, native.cols, c0, c1, fc);
      const double top = native.at<double>(r0, c0) * (1 - fc) + native.at<double>(r0, c1) * fc;
      const double bottom = native.at<double>(r1, c0) * (1 - fc) + native.at<double>(r1, c1) * fc;
      o.at<double>(r, c) = top * (1 - fr) + bottom * fr;
    }
  return o;
}

// The measure on its native grid (one sample per 2^first_level pixels).
inline cv::Mat reference_native(const cv::Mat& frame, const FocusMeasureParams& p) {
  cv::Mat x;
  frame.convertTo(x, CV_64F);
  for (int l = 1; l < p.first_level; ++l) x = reference_aligned_dwt(x, p.wavelet).approx;
  const int k = p.window >> p.first_level;
  const Bands b1 = reference_aligned_dwt(x, p.wavelet);
  cv::Mat fm = reference_level(b1, k);
  if (p.levels == 2) {
    const cv::Mat v2 = reference_level(reference_aligned_dwt(b1.approx, p.wavelet), k / 2);
    fm += p.level2_weight * reference_resample(v2, fm.size(), 2.0, 0.5, 1);
  }
  return fm;
}

}  // namespace focusdepth::reference
