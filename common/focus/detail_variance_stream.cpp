#include "focus/detail_variance_stream.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <utility>

#include "focus/box_sum_kernels.hpp"

namespace focusdepth {
namespace {

constexpr int kSources = 4;  // squares, H, V, D

// q = H^2 + V^2 + D^2 for one row of the three detail bands.
FOCUSDEPTH_KERNEL_BODY void squares_body(const float* __restrict h, const float* __restrict v,
                                         const float* __restrict d, float* __restrict q, int n) {
  for (int c = 0; c < n; ++c) q[c] = h[c] * h[c] + v[c] * v[c] + d[c] * d[c];
}

// The summed variance of one sample from the window sums of the squares (s2) and of the bands (sh, sv, sd):
// E[x^2] - E[x]^2 per band (eqs. 2.11–2.13 expanded), summed over the bands.
FOCUSDEPTH_KERNEL_BODY float variance(float s2, float sh, float sv, float sd, float inv) {
  const float mh = sh * inv, mv = sv * inv, md = sd * inv;
  // Rounding can leave a flat window a hair below zero; NaN passes through to the finite check.
  return std::max(s2 * inv - mh * mh - mv * mv - md * md, 0.0f);
}

FOCUSDEPTH_KERNEL_BODY void variance_body(const float* __restrict s2, const float* __restrict sh,
                                          const float* __restrict sv, const float* __restrict sd, float ir,
                                          const float* __restrict inv_c, float* __restrict o, int n) {
  for (int c = 0; c < n; ++c) o[c] = variance(s2[c], sh[c], sv[c], sd[c], ir * inv_c[c]);
}

// One output row straight from the four padded column-sum rows: each window's row sums in registers, never stored.
template <int K>
FOCUSDEPTH_KERNEL_BODY void window_variance_body(const float* __restrict q, const float* __restrict h,
                                                 const float* __restrict v, const float* __restrict d, float ir,
                                                 const float* __restrict inv_c, float* __restrict o, int n) {
  using detail::window_sum;
  for (int c = 0; c < n; ++c)
    o[c] =
        variance(window_sum<K>(q + c), window_sum<K>(h + c), window_sum<K>(v + c), window_sum<K>(d + c), ir * inv_c[c]);
}

void squares_baseline(const float* h, const float* v, const float* d, float* q, int n) { squares_body(h, v, d, q, n); }
FOCUSDEPTH_TARGET_AVX2 void squares_avx2(const float* h, const float* v, const float* d, float* q, int n) {
  squares_body(h, v, d, q, n);
}
void variance_baseline(const float* s2, const float* sh, const float* sv, const float* sd, float ir, const float* inv_c,
                       float* o, int n) {
  variance_body(s2, sh, sv, sd, ir, inv_c, o, n);
}
FOCUSDEPTH_TARGET_AVX2 void variance_avx2(const float* s2, const float* sh, const float* sv, const float* sd, float ir,
                                          const float* inv_c, float* o, int n) {
  variance_body(s2, sh, sv, sd, ir, inv_c, o, n);
}

using WindowVariance = void (*)(const float*, const float*, const float*, const float*, float, const float*, float*,
                                int);
template <int K>
void window_variance_baseline(const float* q, const float* h, const float* v, const float* d, float ir,
                              const float* inv_c, float* o, int n) {
  window_variance_body<K>(q, h, v, d, ir, inv_c, o, n);
}
template <int K>
FOCUSDEPTH_TARGET_AVX2 void window_variance_avx2(const float* q, const float* h, const float* v, const float* d,
                                                 float ir, const float* inv_c, float* o, int n) {
  window_variance_body<K>(q, h, v, d, ir, inv_c, o, n);
}
template <int... K>
constexpr std::array<WindowVariance, sizeof...(K)> baseline_table(std::integer_sequence<int, K...>) {
  return {window_variance_baseline<K + 1>...};
}
template <int... K>
constexpr std::array<WindowVariance, sizeof...(K)> avx2_table(std::integer_sequence<int, K...>) {
  return {window_variance_avx2<K + 1>...};
}
constexpr auto kWindowVarianceBaseline = baseline_table(std::make_integer_sequence<int, detail::kFixedWindows>());
constexpr auto kWindowVarianceAvx2 = avx2_table(std::make_integer_sequence<int, detail::kFixedWindows>());

}  // namespace

void DetailVarianceStream::start(cv::Size size, int k, SimdPath path) {
  path_ = path;
  done_ = 0;
  if (!win_.configure(size, k)) return;
  square_slots_ = static_cast<int>(std::bit_ceil(static_cast<unsigned>(k + 1)));
  squares_.assign(static_cast<std::size_t>(square_slots_) * size.width, 0.0f);
  padded_.assign(static_cast<std::size_t>(kSources) * (size.width + k), 0.0f);
  sums_.assign(static_cast<std::size_t>(kSources) * size.width, 0.0f);
}

const float* DetailVarianceStream::source_row(const Dwt2Stream& bands, int i, int r) {
  static constexpr Dwt2Stream::Band kBands[] = {Dwt2Stream::horizontal, Dwt2Stream::horizontal, Dwt2Stream::vertical,
                                                Dwt2Stream::diagonal};
  if (i == 0) return squares_row(r);
  return bands.row(kBands[i], r);
}

int DetailVarianceStream::push(const Dwt2Stream& bands, int a, cv::Mat& dst) {
  const int cols = win_.size.width;
  (path_ == SimdPath::avx2 ? squares_avx2 : squares_baseline)(bands.row(Dwt2Stream::horizontal, a),
                                                              bands.row(Dwt2Stream::vertical, a),
                                                              bands.row(Dwt2Stream::diagonal, a), squares_row(a), cols);
  const int last = a == win_.size.height - 1 ? a : a - win_.after;  // the last row whose window is complete
  for (; done_ <= last; ++done_) variance_row(bands, done_, dst.ptr<float>(done_));
  return done_;
}

void DetailVarianceStream::variance_row(const Dwt2Stream& bands, int a, float* dst) {
  const int cols = win_.size.width;
  const detail::ColumnSumKernels kernels = detail::column_sum_kernels(path_);
  for (int i = 0; i < kSources; ++i)
    detail::step_column_sums(win_, kernels, a, column_sums(i), [&](int r) { return source_row(bands, i, r); });
  const bool avx2 = path_ == SimdPath::avx2;
  const float* padded[kSources];
  for (int i = 0; i < kSources; ++i) padded[i] = column_sums(i) - win_.before;
  if (win_.k <= detail::kFixedWindows) {
    (avx2 ? kWindowVarianceAvx2 : kWindowVarianceBaseline)[win_.k - 1](
        padded[0], padded[1], padded[2], padded[3], win_.inv_rows[a], win_.inv_cols.data(), dst, cols);
    return;
  }
  const detail::HorizontalSumKernel horizontal_sum = detail::horizontal_sum_kernel(path_);
  float* sums[kSources];
  for (int i = 0; i < kSources; ++i) {
    sums[i] = sums_.data() + static_cast<std::size_t>(i) * cols;
    horizontal_sum(padded[i], sums[i], cols, win_.k);
  }
  (avx2 ? variance_avx2 : variance_baseline)(sums[0], sums[1], sums[2], sums[3], win_.inv_rows[a], win_.inv_cols.data(),
                                             dst, cols);
}

}  // namespace focusdepth
