#pragma once
// The kernels of the clipped window sums (clipped_box_sum.hpp), shared by ClippedBoxSum, which sums whole images,
// and DetailVarianceStream, which sums VWC's bands row by row as the transform makes them. Both add in the same
// order, so both give the same sums to the bit.
#include <opencv2/core.hpp>

#include <algorithm>
#include <vector>

#include "focus/simd_path.hpp"

namespace focusdepth::detail {

// The k x k windows over an image of `size`, clipped at its borders: window (a, b) reaches `before` samples back and
// `after` ahead, and its sample count is 1 / (inv_rows[a] * inv_cols[b]).
struct ClippedWindows {
  cv::Size size{0, 0};
  int k = 0, before = 0, after = 0;
  std::vector<float> inv_rows, inv_cols;
  // False (and nothing recomputed) when size and k are unchanged.
  bool configure(cv::Size s, int window);
};

// One row step of a running column sum: cs += enter - leave, either may be null; (cs + enter) - leave.
using SlideKernel = void (*)(float* cs, const float* enter, const float* leave, int n);
// d[c] = p[c] + ... + p[c+k-1].
using HorizontalSumKernel = void (*)(const float* p, float* d, int n, int k);
// cs = (from_zero ? 0 : cs) + rows[0] + ... + rows[count-1], count 1 to 4, added one after the other as `count`
// slides would, in one pass (cs loaded and stored once, not once a row).
using AddRowsKernel = void (*)(float* cs, const float* const* rows, int count, bool from_zero, int n);
struct ColumnSumKernels {
  SlideKernel slide;
  AddRowsKernel add_rows;
};
ColumnSumKernels column_sum_kernels(SimdPath path);
HorizontalSumKernel horizontal_sum_kernel(SimdPath path);

// Steps the column sums cs (cols samples) to output row a: adds the row entering the window and drops the one
// leaving it, and sums every k-th row directly instead, so float rounding cannot drift further than k rows.
// row_of(r) is source row r.
template <class RowOf>
void step_column_sums(const ClippedWindows& w, const ColumnSumKernels& kernels, int a, float* cs, RowOf&& row_of) {
  const int rows = w.size.height, cols = w.size.width;
  if (a % w.k == 0) {
    const int r_begin = std::max(0, a - w.before), r_end = std::min(rows, a + w.after + 1);
    for (int r = r_begin; r < r_end; r += 4) {  // in groups of four: rows may be ring slots, not one array
      const float* group[4];
      const int count = std::min(4, r_end - r);
      for (int i = 0; i < count; ++i) group[i] = row_of(r + i);
      kernels.add_rows(cs, group, count, r == r_begin, cols);
    }
  } else {
    kernels.slide(cs, a + w.after < rows ? row_of(a + w.after) : nullptr,
                  a - w.before - 1 >= 0 ? row_of(a - w.before - 1) : nullptr, cols);
  }
}

// Windows up to kFixedWindows samples are summed by window_sum<K>, in one pass; wider ones a pass per four taps.
constexpr int kFixedWindows = 16;

// p[0] + ... + p[K-1] in the order every window sum here uses: ((p0 + p1) + (p2 + p3)), then each further group of
// four, then the rest one by one.
template <int K>
FOCUSDEPTH_KERNEL_BODY float window_sum(const float* __restrict q) {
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
  return s;
}

}  // namespace focusdepth::detail
