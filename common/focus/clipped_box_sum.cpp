#include "focus/clipped_box_sum.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "focus/simd_path.hpp"

namespace focusdepth {
namespace {

std::vector<float> inverse_counts(int n, int before, int after) {
  std::vector<float> inv(n);
  for (int i = 0; i < n; ++i) {
    const int count = std::min(n - 1, i + after) - std::max(0, i - before) + 1;
    inv[i] = 1.0f / static_cast<float>(count);
  }
  return inv;
}

// d[c] = p[c] + ... + p[c+k-1], four taps per pass so the running output is loaded and stored k/4 times, not k.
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

// One row step of the column sums, then their row sums: cs += enter - leave (either may be null) and d = the k-wide
// sums of p (cs lies inside p, `before` samples in). (cs + enter) - leave is the order the sums always had.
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
// The same sums for a window known at compile time, in one pass (each output stored once, not once per pass), added
// in horizontal_sum's order: ((p0 + p1) + (p2 + p3)), then each further group of four, then the rest one by one.
template <int K>
FOCUSDEPTH_KERNEL_BODY void horizontal_sum_fixed(const float* __restrict p, float* __restrict d, int n) {
  for (int c = 0; c < n; ++c) {
    const float* q = p + c;
    float s;
    int i;
    if constexpr (K >= 4) {
      s = (q[0] + q[1]) + (q[2] + q[3]);
      i = 4;
    } else {
      s = q[0];
      i = 1;
    }
    for (; i + 4 <= K; i += 4) s += (q[i] + q[i + 1]) + (q[i + 2] + q[i + 3]);
    for (; i < K; ++i) s += q[i];
    d[c] = s;
  }
}

// Windows up to kFixedWindows band samples (VWC's default 12-pixel window: 6 on level 1, 3 on level 2) take the
// one-pass sum; wider ones the pass-per-four-taps one.
constexpr int kFixedWindows = 16;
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

struct BoxKernels {
  void (*slide)(float*, const float*, const float*, int);
  void (*horizontal_sum)(const float*, float*, int, int);
};
const BoxKernels& box_kernels() {
  static constexpr BoxKernels baseline{slide_baseline, horizontal_sum_baseline};
  static constexpr BoxKernels avx2{slide_avx2, horizontal_sum_avx2};
  return active_simd_path() == SimdPath::avx2 ? avx2 : baseline;
}

}  // namespace

void ClippedBoxSum::configure(cv::Size size, int k) {
  if (size == size_ && k == k_) return;
  size_ = size;
  k_ = k;
  before_ = (k - 1) / 2;
  after_ = k / 2;
  inv_rows_ = inverse_counts(size.height, before_, after_);
  inv_cols_ = inverse_counts(size.width, before_, after_);
  padded_.assign(static_cast<std::size_t>(kMaxSources) * (size.width + k), 0.0f);
  out_rows_.assign(static_cast<std::size_t>(kMaxSources) * size.width, 0.0f);
}

void ClippedBoxSum::advance(int a, const cv::Mat& src, int i) {
  const int rows = size_.height, cols = size_.width;
  const BoxKernels& kernels = box_kernels();
  float* column_sum = padded(i) + before_;
  if (a % k_ == 0) {
    std::fill(column_sum, column_sum + cols, 0.0f);
    const int r_end = std::min(rows, a + after_ + 1);
    for (int r = std::max(0, a - before_); r < r_end; ++r) kernels.slide(column_sum, src.ptr<float>(r), nullptr, cols);
  } else {
    const float* enter = a + after_ < rows ? src.ptr<float>(a + after_) : nullptr;
    const float* leave = a - before_ - 1 >= 0 ? src.ptr<float>(a - before_ - 1) : nullptr;
    kernels.slide(column_sum, enter, leave, cols);
  }
  kernels.horizontal_sum(padded(i), out_row(i), cols, k_);
}

void ClippedBoxSum::sum(const cv::Mat& src, cv::Mat& dst) {
  dst.create(size_, CV_32F);
  sum_rows({&src}, [&](int a, const float* const* sums) { std::copy(sums[0], sums[0] + size_.width, dst.ptr<float>(a)); });
}

}  // namespace focusdepth
