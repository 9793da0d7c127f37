#include "focus/variance_of_wavelet_coefficients.hpp"

#include <algorithm>

#include "focus/frame_checks.hpp"
#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

// q = H^2 + V^2 + D^2 for one row of the three detail bands.
FOCUSDEPTH_KERNEL_BODY void squares_body(const float* __restrict h, const float* __restrict v,
                                         const float* __restrict d, float* __restrict q, int n) {
  for (int c = 0; c < n; ++c) q[c] = h[c] * h[c] + v[c] * v[c] + d[c] * d[c];
}

// One output row of the summed variances from the window sums of the squares (s2) and of the bands (sh, sv, sd).
FOCUSDEPTH_KERNEL_BODY void variance_body(const float* __restrict s2, const float* __restrict sh,
                                          const float* __restrict sv, const float* __restrict sd, float ir,
                                          const float* __restrict inv_c, float* __restrict o, int n) {
  for (int c = 0; c < n; ++c) {
    const float inv = ir * inv_c[c];
    const float mh = sh[c] * inv, mv = sv[c] * inv, md = sd[c] * inv;
    // Rounding can leave a flat window a hair below zero; NaN passes through to the finite check.
    o[c] = std::max(s2[c] * inv - mh * mh - mv * mv - md * md, 0.0f);
  }
}

void squares_baseline(const float* h, const float* v, const float* d, float* q, int n) { squares_body(h, v, d, q, n); }
FOCUSDEPTH_TARGET_AVX2 void squares_avx2(const float* h, const float* v, const float* d, float* q, int n) {
  squares_body(h, v, d, q, n);
}
void variance_baseline(const float* s2, const float* sh, const float* sv, const float* sd, float ir,
                       const float* inv_c, float* o, int n) {
  variance_body(s2, sh, sv, sd, ir, inv_c, o, n);
}
FOCUSDEPTH_TARGET_AVX2 void variance_avx2(const float* s2, const float* sh, const float* sv, const float* sd, float ir,
                                          const float* inv_c, float* o, int n) {
  variance_body(s2, sh, sv, sd, ir, inv_c, o, n);
}

}  // namespace

VarianceOfWaveletCoefficients::VarianceOfWaveletCoefficients(const FocusMeasureParams& p)
    : params_(p), dwt1_(p.wavelet), dwt2_(p.wavelet) {
  params_.validate();
  coarse_.assign(static_cast<std::size_t>(params_.first_level - 1), Dwt2(params_.wavelet));
}

NativeGrid VarianceOfWaveletCoefficients::native_grid() const {
  const double step = static_cast<double>(1 << params_.first_level);
  return {step, (step - 1.0) / 2.0};
}

cv::Size VarianceOfWaveletCoefficients::output_size(cv::Size frame) const {
  return strided_size(frame, params_.stride);
}

void VarianceOfWaveletCoefficients::detail_variance(const Dwt2Bands& bands, ClippedBoxSum& box, cv::Mat& squares,
                                                    cv::Mat& dst) {
  const cv::Size size = bands.horizontal.size();
  const int cols = size.width;
  const bool avx2 = active_simd_path() == SimdPath::avx2;
  const auto square_row = avx2 ? squares_avx2 : squares_baseline;
  const auto variance = avx2 ? variance_avx2 : variance_baseline;
  // The three bands' sums of squares share one window sum: sum_b S2_b = window sum of (H^2 + V^2 + D^2). Each row
  // of it is made just before the window sums first read it, while that row of the bands is in cache for both.
  squares.create(size, CV_32F);
  const std::vector<float>& inv_r = box.inverse_row_counts();
  const float* inv_c = box.inverse_col_counts().data();
  dst.create(size, CV_32F);
  // Variance = E[x^2] - E[x]^2 per band (eqs. 2.11–2.13 expanded), summed over the bands, row by row as the window
  // sums come out.
  box.sum_rows(
      {&squares, &bands.horizontal, &bands.vertical, &bands.diagonal},
      [&](int a, const float* const* sums) {
        variance(sums[0], sums[1], sums[2], sums[3], inv_r[a], inv_c, dst.ptr<float>(a), cols);
      },
      [&](int r) {
        square_row(bands.horizontal.ptr<float>(r), bands.vertical.ptr<float>(r), bands.diagonal.ptr<float>(r),
                   squares.ptr<float>(r), cols);
      });
}

void VarianceOfWaveletCoefficients::compute_band_grid(const cv::Mat& frame, cv::Mat& fm) {
  detail::check_focus_frame(frame, params_.window);
  cv::Mat input = frame;  // the approximation the first measured level is taken of
  for (Dwt2& t : coarse_) {
    t.compute_aligned(input, coarse_bands_);
    input = coarse_bands_.approx;
  }
  const int first = params_.window >> params_.first_level;  // window in band samples of the first measured level
  dwt1_.compute_aligned(input, level1_);
  box1_.configure(level1_.horizontal.size(), first);
  detail_variance(level1_, box1_, squares1_, fm);
  if (params_.levels >= 2) {
    dwt2_.compute_aligned(level1_.approx, level2_);
    box2_.configure(level2_.horizontal.size(), first / 2);
    detail_variance(level2_, box2_, squares2_, variance2_);
    // Level-2 sample c covers level-1 samples 2c and 2c+1: centred at 2c + 0.5 in level-1 units, a stride-1 output.
    level2_up_.configure(variance2_.size(), NativeGrid{2.0, 0.5}, fm.size(), 1);
    level2_up_.resample(variance2_, variance2_up_);
    cv::scaleAdd(variance2_up_, params_.level2_weight, fm, fm);
  }
  detail::check_finite_measure(frame, fm);
}

void VarianceOfWaveletCoefficients::compute(const cv::Mat& frame, cv::Mat& fm) {
  detail::check_focus_frame(frame, params_.window);
  cv::Size native = frame.size();
  for (int l = 0; l < params_.first_level; ++l) native = {aligned_length(native.width), aligned_length(native.height)};
  output_.configure(native, native_grid(), output_size(frame.size()), params_.stride);
  if (output_.identity()) {
    compute_band_grid(frame, fm);
    return;
  }
  compute_band_grid(frame, native_);
  output_.resample(native_, fm);
}

}  // namespace focusdepth
