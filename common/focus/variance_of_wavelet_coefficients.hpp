#pragma once
// Variance of Wavelet Coefficients (thesis eqs. 2.11–2.13): for each level-1 band sample, the variance of the LH, HL
// and HH coefficients in a window around it, summed over the three bands,
//   FM = 1/(w*l) * sum_{b in LH,HL,HH} sum_{(i,j) in E_b} (W_b(i,j) - mu_b)^2,
// with the window E of `window` full-resolution pixels taken as window/2 band samples (clipped at the borders, where
// the count of real samples replaces w*l). Level 2 (§2.2.4, §3.2.2) is the same on dwt2 of level 1's approximation
// with the window halved again; its variance, interpolated bilinearly onto level 1's grid, is added with weight
// level2_weight. A level-2 coefficient of an orthonormal transform stands for four times the pixels of a level-1 one,
// so weight 1 adds variance per coefficient and 0.25 (the default) adds energy per pixel, which ranks focus better
// on the HCI14 stacks (mean correlation 0.879 against 0.876 for weight 1).
//
// The native grid is the level-1 band grid (one sample per 2x2 pixels, every band aligned on it: aligned_offsets in
// dwt2.hpp): the window variance has no finer detail, so stride 2 is exact and stride 1 is bilinear interpolation.
//
// With first_level L > 1 (FocusMeasureParams::first_level: a wider focus response for sparse sweeps) the same runs
// on the approximation of L − 1 levels of dwt2 instead of the frame: its "level 1" is the frame's level L, its
// native grid one sample per 2^L x 2^L pixels, resampled bilinearly to the stride.
#include <opencv2/core.hpp>

#include <vector>

#include "focus/detail_variance_stream.hpp"
#include "focus/dwt2.hpp"
#include "focus/dwt2_stream.hpp"
#include "focus/focus_measure.hpp"
#include "focus/output_grid.hpp"

namespace focusdepth {

class VarianceOfWaveletCoefficients final : public FocusMeasure {
 public:
  explicit VarianceOfWaveletCoefficients(const FocusMeasureParams& p);
  cv::Size output_size(cv::Size frame) const override;
  void compute(const cv::Mat& frame, cv::Mat& fm) override;
  // The measure on its native grid (aligned_length applied first_level times to H and W), before resampling to the
  // stride.
  void compute_band_grid(const cv::Mat& frame, cv::Mat& fm);
  // Where that grid's samples sit in the frame: step 2^L, centred on the 2^L pixels each stands for.
  NativeGrid native_grid() const;

 private:
  // Adds level 2's variance, resampled onto level 1's grid and weighted, to the rows of fm from `done` on whose
  // level-1 (level1_rows) and level-2 (level2_rows) rows are all made. Returns the rows of fm now finished.
  int add_level2(int done, int level1_rows, int level2_rows, cv::Mat& fm);

  FocusMeasureParams params_;
  std::vector<Dwt2> coarse_;  // first_level − 1 transforms down to the first measured level's input
  Dwt2Bands coarse_bands_;
  // Both levels run as one pass down the frame: each input row feeds level 1's transform; each band row it
  // completes feeds level 1's variance and, its approximation, level 2's transform; the fm rows are finished as the
  // level-2 rows they interpolate arrive. Only rings of rows are kept (the frame is read once, no band image stored).
  Dwt2Stream level1_, level2_;
  DetailVarianceStream variance1_, variance2_;
  GridResampler level2_up_, output_;
  cv::Mat level2_fm_, native_;
  std::vector<float> level2_row_;  // one row of level 2's variance on level 1's grid
};

}  // namespace focusdepth
