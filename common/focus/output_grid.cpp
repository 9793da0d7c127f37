#include "focus/output_grid.hpp"

#include <algorithm>
#include <cmath>

#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

// One row interpolated down the columns: row = a + w (b - a).
FOCUSDEPTH_KERNEL_BODY void rows_body(const float* __restrict a, const float* __restrict b, float w,
                                      float* __restrict row, int n) {
  for (int c = 0; c < n; ++c) row[c] = a[c] + w * (b[c] - a[c]);
}

// Doubling along the row, where output 2j+1 sits a quarter and 2j+2 three quarters of the way from sample j to j+1
// (the level-1 grid from the level-2 one, VWC's stride 1): the same a + w (b - a) as the tapped path, without the
// per-sample tap lookups that keep it scalar.
FOCUSDEPTH_KERNEL_BODY void double_body(const float* __restrict row, float* __restrict o, int pairs) {
  for (int j = 0; j < pairs; ++j) {
    const float a = row[j], d = row[j + 1] - row[j];
    o[2 * j + 1] = a + 0.25f * d;
    o[2 * j + 2] = a + 0.75f * d;
  }
}

void rows_baseline(const float* a, const float* b, float w, float* row, int n) { rows_body(a, b, w, row, n); }
FOCUSDEPTH_TARGET_AVX2 void rows_avx2(const float* a, const float* b, float w, float* row, int n) {
  rows_body(a, b, w, row, n);
}
void double_baseline(const float* row, float* o, int pairs) { double_body(row, o, pairs); }
FOCUSDEPTH_TARGET_AVX2 void double_avx2(const float* row, float* o, int pairs) { double_body(row, o, pairs); }

}  // namespace

cv::Size strided_size(cv::Size frame, int stride) {
  return {(frame.width + stride - 1) / stride, (frame.height + stride - 1) / stride};
}

std::vector<GridResampler::Tap> GridResampler::taps(int native, int out, NativeGrid grid, int stride) {
  std::vector<Tap> t(out);
  for (int r = 0; r < out; ++r) {
    const double centre = r * stride + (stride - 1) / 2.0;
    const double u = std::clamp((centre - grid.origin) / grid.step, 0.0, static_cast<double>(native - 1));
    t[r].i0 = static_cast<int>(std::floor(u));
    t[r].i1 = std::min(t[r].i0 + 1, native - 1);
    t[r].w1 = static_cast<float>(u - t[r].i0);
  }
  return t;
}

void GridResampler::configure(cv::Size native, NativeGrid grid, cv::Size out, int stride) {
  if (native == native_ && out == out_ && stride == stride_ && grid.step == grid_.step && grid.origin == grid_.origin)
    return;
  native_ = native;
  out_ = out;
  grid_ = grid;
  stride_ = stride;
  row_taps_ = taps(native.height, out.height, grid, stride);
  col_taps_ = taps(native.width, out.width, grid, stride);
  identity_ = native == out;
  for (int r = 0; identity_ && r < out.height; ++r) identity_ = row_taps_[r].i0 == r && row_taps_[r].w1 == 0.0f;
  for (int c = 0; identity_ && c < out.width; ++c) identity_ = col_taps_[c].i0 == c && col_taps_[c].w1 == 0.0f;
  row_.resize(native.width);
  doubled_pairs_ = 0;
  auto is = [&](int c, int i0, float w1) {
    return c < out.width && col_taps_[c].i0 == i0 && col_taps_[c].i1 == i0 + 1 && col_taps_[c].w1 == w1;
  };
  while (is(2 * doubled_pairs_ + 1, doubled_pairs_, 0.25f) && is(2 * doubled_pairs_ + 2, doubled_pairs_, 0.75f))
    ++doubled_pairs_;
}

void GridResampler::resample(const cv::Mat& native, cv::Mat& out) {
  CV_Assert(native.type() == CV_32F && native.size() == native_);
  out.create(out_, CV_32F);
  if (identity_) {
    native.copyTo(out);
    return;
  }
  for (int r = 0; r < out_.height; ++r) resample_row(native, r, out.ptr<float>(r));
}

void GridResampler::resample_row(const cv::Mat& native, int r, float* o) {
  const bool avx2 = active_simd_path() == SimdPath::avx2;
  const auto interpolate_rows = avx2 ? rows_avx2 : rows_baseline;
  const auto double_row = avx2 ? double_avx2 : double_baseline;
  const int tapped_from = doubled_pairs_ > 0 ? 2 * doubled_pairs_ + 1 : 0;
  const Tap& tr = row_taps_[r];
  interpolate_rows(native.ptr<float>(tr.i0), native.ptr<float>(tr.i1), tr.w1, row_.data(), native_.width);
  auto tapped = [&](int c) {
    const Tap& tc = col_taps_[c];
    o[c] = row_[tc.i0] + tc.w1 * (row_[tc.i1] - row_[tc.i0]);
  };
  if (doubled_pairs_ > 0) {
    tapped(0);
    double_row(row_.data(), o, doubled_pairs_);
  }
  for (int c = tapped_from; c < out_.width; ++c) tapped(c);
}

}  // namespace focusdepth
