#pragma once
// VWC's measure on one level (eqs. 2.11–2.13): the window variances of the three detail bands, summed, made row by
// row as Dwt2Stream completes band rows. Window sums are clipped at the borders exactly as ClippedBoxSum's (same
// order of additions, so the same sums to the bit); the three bands' sums of squares share one window sum,
// sum_b S2_b = window sum of (H^2 + V^2 + D^2), kept as a ring of k + 1 rows (or more); the row sums and the variance
// are one pass over the column sums, so no window-sum row is stored.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/box_sum_kernels.hpp"
#include "focus/dwt2_stream.hpp"
#include "focus/simd_path.hpp"

namespace focusdepth {

class DetailVarianceStream {
 public:
  // Bands of `size`, windows of k x k band samples. Allocates only when size or k change.
  void start(cv::Size size, int k, SimdPath path);
  // Aligned row a of bands is complete (and its k rows before it still readable): makes every variance row whose
  // window is now complete into dst (CV_32F of the bands' size). Returns how many rows of dst are done.
  int push(const Dwt2Stream& bands, int a, cv::Mat& dst);
  // How far back from the newest band row push reads.
  int history() const { return win_.k; }

 private:
  const float* source_row(const Dwt2Stream& bands, int i, int r);
  void variance_row(const Dwt2Stream& bands, int a, float* dst);
  float* column_sums(int i) {
    return padded_.data() + static_cast<std::size_t>(i) * (win_.size.width + win_.k) + win_.before;
  }
  float* squares_row(int r) {
    return squares_.data() + static_cast<std::size_t>(r & (square_slots_ - 1)) * win_.size.width;
  }

  detail::ClippedWindows win_;
  int done_ = 0;
  int square_slots_ = 0;  // at least k + 1, a power of two (a mask, not a division)
  SimdPath path_ = SimdPath::baseline;
  std::vector<float> squares_;  // ring: H^2 + V^2 + D^2 of the last k + 1 band rows
  // Sources squares, H, V, D: each one row of column sums with win_.before zeros in front and win_.after behind; and,
  // for windows too wide for the fused pass, one row of window sums.
  std::vector<float> padded_, sums_;
};

}  // namespace focusdepth
