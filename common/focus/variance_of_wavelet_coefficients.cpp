#include "focus/variance_of_wavelet_coefficients.hpp"

#include <algorithm>

#include "focus/frame_checks.hpp"
#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

// fm += weight * level2 for one row (what cv::scaleAdd computes, without its per-call overhead at 240 calls a frame).
template <bool Fused>
FOCUSDEPTH_KERNEL_BODY void add_weighted_body(const float* __restrict level2, float weight, float* __restrict fm,
                                              int n) {
  for (int c = 0; c < n; ++c) fm[c] = mul_add<Fused>(level2[c], weight, fm[c]);
}
void add_weighted_baseline(const float* level2, float weight, float* fm, int n) {
  add_weighted_body<false>(level2, weight, fm, n);
}
FOCUSDEPTH_TARGET_AVX2 void add_weighted_avx2(const float* level2, float weight, float* fm, int n) {
  add_weighted_body<true>(level2, weight, fm, n);
}

}  // namespace

VarianceOfWaveletCoefficients::VarianceOfWaveletCoefficients(const FocusMeasureParams& p)
    : params_(p), level1_(p.wavelet), level2_(p.wavelet) {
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

int VarianceOfWaveletCoefficients::add_level2(int done, int level1_rows, int level2_rows, cv::Mat& fm) {
  const auto add_weighted = active_simd_path() == SimdPath::avx2 ? add_weighted_avx2 : add_weighted_baseline;
  const float weight = static_cast<float>(params_.level2_weight);
  for (; done < level1_rows && level2_up_.needed_native_rows(done) <= level2_rows; ++done) {
    level2_up_.resample_row(level2_fm_, done, level2_row_.data());
    add_weighted(level2_row_.data(), weight, fm.ptr<float>(done), fm.cols);
  }
  return done;
}

void VarianceOfWaveletCoefficients::compute_band_grid(const cv::Mat& frame, cv::Mat& fm) {
  detail::check_focus_frame(frame, params_.window);
  cv::Mat input = frame;  // the approximation the first measured level is taken of
  for (Dwt2& t : coarse_) {
    t.compute_aligned(input, coarse_bands_);
    input = coarse_bands_.approx;
  }
  const int first = params_.window >> params_.first_level;  // window in band samples of the first measured level
  const bool two_levels = params_.levels >= 2;
  const SimdPath path = active_simd_path();
  level1_.start(input.size(), first, path);
  variance1_.start(level1_.band_size(), first, path);
  fm.create(level1_.band_size(), CV_32F);
  if (two_levels) {
    level2_.start(level1_.band_size(), first / 2, path);
    variance2_.start(level2_.band_size(), first / 2, path);
    level2_fm_.create(level2_.band_size(), CV_32F);
    // Level-2 sample c covers level-1 samples 2c and 2c+1: centred at 2c + 0.5 in level-1 units, a stride-1 output.
    level2_up_.configure(level2_fm_.size(), NativeGrid{2.0, 0.5}, fm.size(), 1);
    level2_row_.resize(fm.cols);
  }
  int level1_rows = 0, level2_rows = 0, finished = 0;
  for (int r = 0; r < input.rows; ++r) {
    const cv::Range complete = level1_.push(input.ptr(r), input.depth());
    for (int a = complete.start; a < complete.end; ++a) {
      level1_rows = variance1_.push(level1_, a, fm);
      if (!two_levels) continue;
      const cv::Range complete2 = level2_.push(level1_.row(Dwt2Stream::approx, a), CV_32F);
      for (int b = complete2.start; b < complete2.end; ++b) level2_rows = variance2_.push(level2_, b, level2_fm_);
      finished = add_level2(finished, level1_rows, level2_rows, fm);
    }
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
