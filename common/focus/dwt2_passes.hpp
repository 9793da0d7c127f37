#pragma once
// The two separable passes of one dwt2 level (dwt2.hpp), shared by Dwt2, which transforms whole images, and
// Dwt2Stream, which transforms row by row: one implementation, so the two give the same coefficients to the bit.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/simd_path.hpp"

namespace focusdepth::detail {

// pywt's 'symmetric' extension: index i of a signal of n samples mirrored about its half-sample ends, repeated with
// period 2n (so a filter longer than the signal still finds a value; pywt does the same).
int mirror(int i, int n);

// The row pass: one input row (CV_8U, CV_16U or CV_32F samples), converted to float, filtered with dec_lo and dec_hi
// and decimated, keeping only the pywt output samples asked for (filtering fused with decimation).
class Dwt2RowPass {
 public:
  // Rows of `cols` samples; keeps pywt output samples out_cols. Recomputes its maps only when those change.
  void configure(int cols, cv::Range out_cols, const std::vector<float>& dec_lo, const std::vector<float>& dec_hi,
                 SimdPath path);
  int outputs() const { return nc_; }
  void filter(const void* row, int depth, float* lo, float* hi);

 private:
  int cols_ = -1, nc_ = 0, first_ = 0, base_ = 0, interior_begin_ = 0, interior_end_ = 0, taps_per_branch_ = 0;
  SimdPath path_ = SimdPath::baseline;
  float taps_[4 * 6] = {};         // polyphase taps, reversed: lo even, lo odd, hi even, hi odd
  std::vector<int> col_map_;       // mirrored input column of each extended-row sample
  std::vector<float> even_, odd_;  // one input row, mirrored out to the filter's reach, as its polyphase parts
};

// The column pass: one output row of the four bands from F (filter length) rows of the row pass, lo_rows[j] and
// hi_rows[j] being extended row 2t + F - 1 - j of output row t.
using Dwt2ColumnKernel = void (*)(const float* const* lo_rows, const float* const* hi_rows, const float* dec_lo,
                                  const float* dec_hi, float* approx, float* horizontal, float* vertical,
                                  float* diagonal, int n);
Dwt2ColumnKernel dwt2_column_kernel(int filter_length, SimdPath path);

}  // namespace focusdepth::detail
