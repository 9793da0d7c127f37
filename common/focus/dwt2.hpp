#pragma once
// One level of the separable 2-D discrete wavelet transform, equal to PyWavelets' dwt2 in its default boundary mode
// 'symmetric' (half-sample mirror: ... x1 x0 | x0 x1 ... x[n-1] | x[n-1] x[n-2] ...). 'symmetric' is chosen over
// 'periodization' because a car scene's left and right (top and bottom) edges are unrelated: wrapping them would put
// a false edge, i.e. false focus energy, along every border.
//
// Along one axis of length n, pywt's output has floor((n + F - 1) / 2) samples (F = filter length) and
//   out[o] = sum_j f[j] * x[2o + 1 - j]     (x mirrored beyond its ends),
// so sample o is centred on input position 2o + 1.5 - F/2. The focus measure wants the samples centred on the pixel
// pairs (2a, 2a+1), a = 0..ceil(n/2)-1: those are o = a + aligned_offset(w), a contiguous window of pywt's output.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/wavelet.hpp"

namespace focusdepth {

struct Dwt2Bands {
  cv::Mat approx;      // cA: low-pass along rows and columns
  cv::Mat horizontal;  // cH: high-pass down the columns (responds to horizontal edges), pywt's 'da'
  cv::Mat vertical;    // cV: high-pass along the rows (responds to vertical edges), pywt's 'ad'
  cv::Mat diagonal;    // cD: high-pass both ways, pywt's 'dd'
};

int dwt_length(int n, Wavelet w);  // pywt.dwt_coeff_len(n, F, 'symmetric')
// First pywt sample centred on pixels (0, 1): N/2 for dbN (N odd: exactly centred; N even: one full-resolution pixel
// late, as an even filter length has no centred sample).
int aligned_offset(Wavelet w);
int aligned_length(int n);         // ceil(n / 2): one sample per pixel pair

// A reusable transform: keeps its scratch rows, so computing frame after frame of one size allocates nothing.
// compute() evaluates only the output samples asked for (rows x cols of pywt's output grid), fusing filtering with
// decimation, so a window of the output costs only what it keeps. Input: single channel CV_8U, CV_16U or CV_32F.
class Dwt2 {
 public:
  explicit Dwt2(Wavelet w);
  Wavelet wavelet() const { return wavelet_; }
  void compute(const cv::Mat& image, cv::Range out_rows, cv::Range out_cols, Dwt2Bands& out);
  // All of pywt's output: dwt2(image, wavelet, mode='symmetric').
  void compute_full(const cv::Mat& image, Dwt2Bands& out);
  // The pixel-aligned window: aligned_length(rows) x aligned_length(cols) samples.
  void compute_aligned(const cv::Mat& image, Dwt2Bands& out);

 private:
  Wavelet wavelet_;
  std::vector<float> lo_, hi_;        // dec_lo, dec_hi as float
  std::vector<float> even_, odd_;     // one input row, mirrored out to the filter's reach, as its polyphase parts
  std::vector<int> col_map_;          // mirrored input column of each extended-row sample
  cv::Mat row_lo_, row_hi_;           // the row pass: the input rows the column pass reads, filtered and decimated
  std::vector<int> row_map_;          // for each extended row, its row in row_lo_/row_hi_
};

// Convenience: a fresh transform of a CV_32F (or 8U/16U) image, all of pywt's output.
Dwt2Bands dwt2(const cv::Mat& image_f32, Wavelet w);

}  // namespace focusdepth
