#pragma once
// dwt2's pixel-aligned bands (Dwt2::compute_aligned, the same coefficients to the bit) made row by row as the input
// rows arrive, so a consumer reads each band row while it is still in cache and no band image is ever stored: the
// transform keeps only the few row-pass rows its filters reach over and a ring of recent band rows.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/dwt2.hpp"
#include "focus/dwt2_passes.hpp"

namespace focusdepth {

class Dwt2Stream {
 public:
  enum Band { approx, horizontal, vertical, diagonal };

  explicit Dwt2Stream(Wavelet w);
  // Starts the transform of an image of `input` size (rows then pushed in order); a consumer may read band rows up
  // to `keep` rows behind the newest complete one. Allocates only when the sizes change. Throws InputError if the
  // image is too small for the aligned bands (as compute_aligned does).
  void start(cv::Size input, int keep, SimdPath path);
  cv::Size band_size() const { return {cols_, rows_}; }
  // The next input row (CV_8U, CV_16U or CV_32F samples, input.width of them). Returns the aligned band rows it
  // completed (all four bands), possibly none; the last input row completes all that remain.
  cv::Range push(const void* row, int depth);
  // Aligned row a of band b (band_size().width samples); valid for the newest complete row and `keep` before it.
  const float* row(Band b, int a) const {
    const int u = a + row_off_[b];
    return band_ring_.data() + (static_cast<std::size_t>(b) * band_slots_ + (u & (band_slots_ - 1))) * nc_ +
           col_off_[b];
  }

 private:
  void make_union_row(int t);
  float* ring_row(std::vector<float>& ring, int r) {
    return ring.data() + static_cast<std::size_t>((r & (in_slots_ - 1))) * nc_;
  }

  std::vector<float> lo_, hi_;  // dec_lo, dec_hi as float
  int first_ = 0, spread_ = 0;  // the bands' smallest pywt offset, and largest minus smallest (aligned_offsets)
  int row_off_[4] = {}, col_off_[4] = {};  // each band's offset inside the union window of all four
  cv::Size input_{0, 0};
  int keep_ = -1, rows_ = 0, cols_ = 0, nr_ = 0, nc_ = 0;  // band rows/cols; union-window rows/cols
  detail::Dwt2RowPass row_pass_;
  detail::Dwt2ColumnKernel column_kernel_ = nullptr;
  std::vector<int> row_map_;            // the input row of each extended row the column pass reads
  std::vector<int> ready_at_;           // union row t can be made once input row ready_at_[t] is in
  int in_slots_ = 0, band_slots_ = 0;   // powers of two: a ring index is a mask, not a division
  std::vector<float> row_lo_, row_hi_;  // ring: the row pass of the last in_slots_ input rows
  std::vector<float> band_ring_;        // ring: the last band_slots_ union rows of each band
  int pushed_ = 0, made_ = 0;           // input rows pushed, union rows made
};

}  // namespace focusdepth
