#pragma once
// One level of the separable 2-D discrete wavelet transform, equal to PyWavelets' dwt2 in its default boundary mode
// 'symmetric' (half-sample mirror: ... x1 x0 | x0 x1 ... x[n-1] | x[n-1] x[n-2] ...). 'symmetric' is chosen over
// 'periodization' because a car scene's left and right (top and bottom) edges are unrelated: wrapping them would put
// a false edge, i.e. false focus energy, along every border.
//
// Along one axis of length n, pywt's output has floor((n + F - 1) / 2) samples (F = filter length) and
//   out[o] = sum_j f[j] * x[2o + 1 - j]     (x mirrored beyond its ends),
// so sample o sees inputs 2o+2-F .. 2o+1. Daubechies filters are minimum-phase, not symmetric: dec_hi's energy sits
// near its first taps and dec_lo's near its last, so along an axis the high-pass sample o responds around input
// 2o + 1 - c_hi and the low-pass one around 2o + 1 - c_lo (c = sum_j j f[j]^2, the energy centroid). The focus
// measure wants every band's sample a to respond around the pixel pair (2a, 2a+1), a = 0..ceil(n/2)-1: that is
// o = a + round((c - 1/2) / 2) for the filter used along that axis (db6: 1 for high-pass, 4 for low-pass), so the
// four bands are four different windows of pywt's output. Without this the H and V bands of db6 would sit 7 pixels
// apart and VWC would add up the energy of different places.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/dwt2_passes.hpp"
#include "focus/wavelet.hpp"

namespace focusdepth {

struct Dwt2Bands {
  cv::Mat approx;      // cA: low-pass along rows and columns
  cv::Mat horizontal;  // cH: high-pass down the columns (responds to horizontal edges), pywt's 'da'
  cv::Mat vertical;    // cV: high-pass along the rows (responds to vertical edges), pywt's 'ad'
  cv::Mat diagonal;    // cD: high-pass both ways, pywt's 'dd'
};

int dwt_length(int n, Wavelet w);  // pywt.dwt_coeff_len(n, F, 'symmetric')

struct AlignedOffsets {
  int low;   // first pywt sample of the low-pass filter's output centred on pixels (0, 1)
  int high;  // the same for the high-pass filter
};
AlignedOffsets aligned_offsets(Wavelet w);  // from the filters' energy centroids, within half a sample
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
  // The pixel-aligned bands: aligned_length(rows) x aligned_length(cols) samples each, every band cut from pywt's
  // output at its own offsets (rows: the filter applied down the columns; cols: the one along the rows). The bands
  // are views into this transform's scratch: valid until its next compute, so chain levels with two transforms.
  void compute_aligned(const cv::Mat& image, Dwt2Bands& out);

 private:
  Wavelet wavelet_;
  std::vector<float> lo_, hi_;        // dec_lo, dec_hi as float
  detail::Dwt2RowPass row_pass_;
  cv::Mat row_lo_, row_hi_;           // the row pass: the input rows the column pass reads, filtered and decimated
  std::vector<int> row_map_;          // for each extended row, its row in row_lo_/row_hi_
  Dwt2Bands union_;                   // compute_aligned: the window covering all four bands' offsets
};

// Convenience: a fresh transform of a CV_32F (or 8U/16U) image, all of pywt's output.
Dwt2Bands dwt2(const cv::Mat& image_f32, Wavelet w);

}  // namespace focusdepth
