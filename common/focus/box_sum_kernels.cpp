#include "focus/box_sum_kernels.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace focusdepth::detail {
namespace {

// d[c] = p[c] + ... + p[c+k-1], four taps per pass so the running output is loaded and stored k/4 times, not k;
// the order of window_sum.
FOCUSDEPTH_KERNEL_BODY void horizontal_sum(const float* __restrict p, float* __restrict d, int n, int k) {
  int i = 0;
  if (k >= 4) {
    for (int c = 0; c < n; ++c) d[c] = (p[c] + p[c + 1]) + (p[c + 2] + p[c + 3]);
    i = 4;
  } else {
    for (int c = 0; c < n; ++c) d[c] = p[c];
    i = 1;
  }
  for (; i + 4 <= k; i += 4) {
    const float* q = p + i;
    for (int c = 0; c < n; ++c) d[c] += (q[c] + q[c + 1]) + (q[c + 2] + q[c + 3]);
  }
  for (; i < k; ++i) {
    const float* q = p + i;
    for (int c = 0; c < n; ++c) d[c] += q[c];
  }
}

FOCUSDEPTH_KERNEL_BODY void slide_body(float* __restrict cs, const float* __restrict enter,
                                       const float* __restrict leave, int n) {
  if (enter != nullptr && leave != nullptr) {
    for (int c = 0; c < n; ++c) cs[c] = (cs[c] + enter[c]) - leave[c];
  } else if (enter != nullptr) {
    for (int c = 0; c < n; ++c) cs[c] += enter[c];
  } else if (leave != nullptr) {
    for (int c = 0; c < n; ++c) cs[c] -= leave[c];
  }
}
void slide_baseline(float* cs, const float* enter, const float* leave, int n) { slide_body(cs, enter, leave, n); }
FOCUSDEPTH_TARGET_AVX2 void slide_avx2(float* cs, const float* enter, const float* leave, int n) {
  slide_body(cs, enter, leave, n);
}

template <int N, bool FromZero>
FOCUSDEPTH_KERNEL_BODY void add_rows_fixed(float* __restrict cs, const float* __restrict r0, const float* __restrict r1,
                                           const float* __restrict r2, const float* __restrict r3, int n) {
  for (int c = 0; c < n; ++c) {
    float s = FromZero ? 0.0f : cs[c];
    s += r0[c];
    if constexpr (N > 1) s += r1[c];
    if constexpr (N > 2) s += r2[c];
    if constexpr (N > 3) s += r3[c];
    cs[c] = s;
  }
}
template <bool FromZero>
FOCUSDEPTH_KERNEL_BODY void add_rows_body(float* cs, const float* const* r, int count, int n) {
  switch (count) {
    case 1: return add_rows_fixed<1, FromZero>(cs, r[0], nullptr, nullptr, nullptr, n);
    case 2: return add_rows_fixed<2, FromZero>(cs, r[0], r[1], nullptr, nullptr, n);
    case 3: return add_rows_fixed<3, FromZero>(cs, r[0], r[1], r[2], nullptr, n);
    default: return add_rows_fixed<4, FromZero>(cs, r[0], r[1], r[2], r[3], n);
  }
}
void add_rows_baseline(float* cs, const float* const* rows, int count, bool from_zero, int n) {
  from_zero ? add_rows_body<true>(cs, rows, count, n) : add_rows_body<false>(cs, rows, count, n);
}
FOCUSDEPTH_TARGET_AVX2 void add_rows_avx2(float* cs, const float* const* rows, int count, bool from_zero, int n) {
  from_zero ? add_rows_body<true>(cs, rows, count, n) : add_rows_body<false>(cs, rows, count, n);
}

template <int K>
FOCUSDEPTH_KERNEL_BODY void horizontal_sum_fixed(const float* __restrict p, float* __restrict d, int n) {
  for (int c = 0; c < n; ++c) d[c] = window_sum<K>(p + c);
}
using FixedSum = void (*)(const float*, float*, int);
template <int K>
void fixed_baseline(const float* p, float* d, int n) {
  horizontal_sum_fixed<K>(p, d, n);
}
template <int K>
FOCUSDEPTH_TARGET_AVX2 void fixed_avx2(const float* p, float* d, int n) {
  horizontal_sum_fixed<K>(p, d, n);
}
template <int... K>
constexpr std::array<FixedSum, sizeof...(K)> baseline_table(std::integer_sequence<int, K...>) {
  return {fixed_baseline<K + 1>...};
}
template <int... K>
constexpr std::array<FixedSum, sizeof...(K)> avx2_table(std::integer_sequence<int, K...>) {
  return {fixed_avx2<K + 1>...};
}
constexpr auto kFixedBaseline = baseline_table(std::make_integer_sequence<int, kFixedWindows>());
constexpr auto kFixedAvx2 = avx2_table(std::make_integer_sequence<int, kFixedWindows>());

void horizontal_sum_baseline(const float* p, float* d, int n, int k) {
  if (k <= kFixedWindows) return kFixedBaseline[k - 1](p, d, n);
  horizontal_sum(p, d, n, k);
}
FOCUSDEPTH_TARGET_AVX2 void horizontal_sum_avx2(const float* p, float* d, int n, int k) {
  if (k <= kFixedWindows) return kFixedAvx2[k - 1](p, d, n);
  horizontal_sum(p, d, n, k);
}

}  // namespace

bool ClippedWindows::configure(cv::Size s, int window) {
  if (s == size && window == k) return false;
  size = s;
  k = window;
  before = (k - 1) / 2;
  after = k / 2;
  auto inverse_counts = [&](int n) {
    std::vector<float> inv(n);
    for (int i = 0; i < n; ++i) {
      const int count = std::min(n - 1, i + after) - std::max(0, i - before) + 1;
      inv[i] = 1.0f / static_cast<float>(count);
    }
    return inv;
  };
  inv_rows = inverse_counts(s.height);
  inv_cols = inverse_counts(s.width);
  return true;
}

ColumnSumKernels column_sum_kernels(SimdPath path) {
  if (path == SimdPath::avx2) return {slide_avx2, add_rows_avx2};
  return {slide_baseline, add_rows_baseline};
}
HorizontalSumKernel horizontal_sum_kernel(SimdPath path) {
  return path == SimdPath::avx2 ? horizontal_sum_avx2 : horizontal_sum_baseline;
}

}  // namespace focusdepth::detail
