// Every SIMD path of VWC (simd_path.hpp) against a reference written from the definitions alone, in double: pywt's
// dwt2 as its formula, eqs. 2.11–2.13 evaluated literally per window, bilinear resampling as output_grid.hpp defines
// it. The paths must also agree with each other bit for bit (same operations in the same order, no FMA).
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <span>
#include <optional>
#include <string>
#include <vector>

#include "focus/dwt2.hpp"
#include "focus/focus_measure.hpp"
#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

int mirror(int i, int n) {  // pywt 'symmetric', period 2n
  int m = i % (2 * n);
  if (m < 0) m += 2 * n;
  return m >= n ? 2 * n - 1 - m : m;
}

// out[o] = sum_j f[j] x[2o + 1 - j] along one axis (axis 1: along the rows, 0: down the columns).
cv::Mat filter_decimate(const cv::Mat& x, std::span<const double> f, int axis) {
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

Bands reference_aligned_dwt(const cv::Mat& x, Wavelet w) {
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
cv::Mat reference_level(const Bands& b, int k) {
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
cv::Mat reference_resample(const cv::Mat& native, cv::Size out, double step, double origin, int stride) {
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
cv::Mat reference_native(const cv::Mat& frame, const FocusMeasureParams& p) {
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

cv::Mat texture(cv::Size size, int seed, int depth) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F), img;
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, img, cv::Size(0, 0), 0.7);
  if (depth == CV_32F) return img;
  cv::Mat out;
  img.convertTo(out, depth);
  return out;
}

std::vector<SimdPath> supported_paths() {
  std::vector<SimdPath> paths{SimdPath::baseline};
  if (simd_path_supported(SimdPath::avx2)) paths.push_back(SimdPath::avx2);
  return paths;
}

class ForcedPath {  // restores the automatic choice even when an assertion fails
 public:
  explicit ForcedPath(SimdPath p) { force_simd_path(p); }
  ~ForcedPath() { force_simd_path(std::nullopt); }
};

TEST(SimdPath, ForcingSelectsThePathAndUnsupportedFallsBack) {
  {
    ForcedPath f(SimdPath::baseline);
    EXPECT_EQ(active_simd_path(), SimdPath::baseline);
  }
  {
    ForcedPath f(SimdPath::avx2);
    EXPECT_EQ(active_simd_path(), simd_path_supported(SimdPath::avx2) ? SimdPath::avx2 : SimdPath::baseline);
  }
}

// Every combination the module accepts, on frames of odd and even sizes: levels 1-2, first_level 1-4, the smallest
// window and larger odd/even ones, strides 1-3, every wavelet, 8-bit and float pixels.
TEST(SimdPath, EveryPathMatchesTheReferenceOnEveryConfiguration) {
  const std::vector<SimdPath> paths = supported_paths();
  std::cout << "paths tested:";
  for (SimdPath p : paths) std::cout << ' ' << simd_path_name(p);
  std::cout << '\n';
  const cv::Size sizes[] = {{37, 29}, {40, 34}, {33, 48}, {70, 67}};
  int checked = 0;
  for (int s = 0; s < 4; ++s) {
    const cv::Mat frame = texture(sizes[s], 10 + s, s % 2 == 0 ? CV_32F : CV_8U);
    for (Wavelet w : {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db4, Wavelet::db5, Wavelet::db6})
      for (int levels : {1, 2})
        for (int first = 1; first <= FocusMeasureParams::kMaxFirstLevel; ++first) {
          FocusMeasureParams p;
          p.levels = levels;
          p.first_level = first;
          p.wavelet = w;
          const int min_window = p.min_vwc_window();
          for (int window : {min_window, min_window + 5, 2 * min_window + 2}) {
            if (window > std::min(frame.rows, frame.cols)) continue;
            p.window = window;
            const cv::Mat native = reference_native(frame, p);
            const double step = 1 << first;
            for (int stride : {1, 2, 3}) {
              p.stride = stride;
              const cv::Size out((frame.cols + stride - 1) / stride, (frame.rows + stride - 1) / stride);
              const cv::Mat ref = reference_resample(native, out, step, (step - 1) / 2, stride);
              double ref_max = 0;
              cv::minMaxLoc(ref, nullptr, &ref_max);
              cv::Mat first_path_fm;
              for (SimdPath path : paths) {
                SCOPED_TRACE(std::string(simd_path_name(path)) + " " + wavelet_name(w) + " size " +
                             std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + " levels " +
                             std::to_string(levels) + " first_level " + std::to_string(first) + " window " +
                             std::to_string(window) + " stride " + std::to_string(stride));
                ForcedPath forced(path);
                auto m = make_focus_measure(p);
                cv::Mat fm;
                m->compute(frame, fm);
                ASSERT_EQ(fm.size(), out);
                cv::Mat fm64;
                fm.convertTo(fm64, CV_64F);
                EXPECT_LT(cv::norm(fm64, ref, cv::NORM_INF) / ref_max, 1e-5);
                if (first_path_fm.empty()) {
                  first_path_fm = fm;
                } else {
                  EXPECT_EQ(cv::norm(fm, first_path_fm, cv::NORM_INF), 0.0) << "paths differ";
                }
                ++checked;
              }
            }
          }
        }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace focusdepth
