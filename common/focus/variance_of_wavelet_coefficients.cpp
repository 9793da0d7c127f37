#include "focus/variance_of_wavelet_coefficients.hpp"

#include <algorithm>

#include "focus/frame_checks.hpp"

namespace focusdepth {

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

void VarianceOfWaveletCoefficients::detail_variance(const Dwt2Bands& bands, ClippedBoxSum& box, cv::Mat& dst) {
  const cv::Size size = bands.horizontal.size();
  const int cols = size.width;
  // The three bands' sums of squares share one window sum: sum_b S2_b = window sum of (H^2 + V^2 + D^2).
  squares_.create(size, CV_32F);
  for (int r = 0; r < size.height; ++r) {
    const float* h = bands.horizontal.ptr<float>(r);
    const float* v = bands.vertical.ptr<float>(r);
    const float* d = bands.diagonal.ptr<float>(r);
    float* q = squares_.ptr<float>(r);
    for (int c = 0; c < cols; ++c) q[c] = h[c] * h[c] + v[c] * v[c] + d[c] * d[c];
  }
  const std::vector<float>& inv_r = box.inverse_row_counts();
  const float* inv_c = box.inverse_col_counts().data();
  dst.create(size, CV_32F);
  // Variance = E[x^2] - E[x]^2 per band (eqs. 2.11–2.13 expanded), summed over the bands, row by row as the window
  // sums come out.
  box.sum_rows({&squares_, &bands.horizontal, &bands.vertical, &bands.diagonal},
               [&](int a, const float* const* sums) {
                 const float* s2 = sums[0];
                 const float* sh = sums[1];
                 const float* sv = sums[2];
                 const float* sd = sums[3];
                 float* o = dst.ptr<float>(a);
                 const float ir = inv_r[a];
                 for (int c = 0; c < cols; ++c) {
                   const float inv = ir * inv_c[c];
                   const float mh = sh[c] * inv, mv = sv[c] * inv, md = sd[c] * inv;
                   // Rounding can leave a flat window a hair below zero; NaN passes through to the finite check.
                   o[c] = std::max(s2[c] * inv - mh * mh - mv * mv - md * md, 0.0f);
                 }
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
  detail_variance(level1_, box1_, fm);
  if (params_.levels >= 2) {
    dwt2_.compute_aligned(level1_.approx, level2_);
    box2_.configure(level2_.horizontal.size(), first / 2);
    detail_variance(level2_, box2_, variance2_);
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
