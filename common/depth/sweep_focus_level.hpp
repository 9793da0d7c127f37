#pragma once
// Which wavelet level the focus measure should start at for a sweep, from how far apart its planes are in pixels of
// blur (FocusMeasureParams::first_level). The model fit (thesis §3.3.4) needs the focus curve's shape, so each
// surface's peak must be seen by more than one plane; VWC on levels 1–2 falls to half at ~1 px of blur, which a
// dense or 40-plane depth-of-field-stepped sweep (planes ~2 px apart, 1 px depth of field either side) samples well,
// but a 10-plane one (~8 px apart) sees with a single plane. Levels 3–4 respond over ~4x the blur.
//
// Measured on the three-object scene (model, lognormal, `focusdepth eval --thesis --method model --first-level L`):
// 10 planes, levels 1–2: std 6.9 / 28.7 / 88.5 cm at 1 / 2 / 4 m, the 2 m and 4 m fits bimodal about the nearest
// plane; levels 3–4: 1.1 / 4.3 / 31.8 cm (level-2 weight 16 both; 1.0 / 3.5 / 33.5 with the 0.25 the tools use
// there). 20 planes (~4 px apart, weight 16): 1.5 / 3.7 / 3.6 cm against 0.10 / 1.2 / 7.4 cm. 40 planes (~2 px):
// the checkerboard of Appendix B is better on levels 1–2 (quick set, mean error 0.29 % against 0.79 %).
#include <vector>

#include "depth/model/blur_profile.hpp"

namespace focusdepth {

// The median gap between neighbouring planes in pixels of blur at focus: s·|1/d_k − 1/d_k+1| (BlurProfile's s).
// 0 with fewer than two planes.
double median_plane_gap_px(const BlurProfile& blur, const std::vector<double>& plane_distances_m);

inline constexpr double kSparseSweepGapPx = 3.0;   // from this median gap on, the sweep is sparse
inline constexpr int kSparseSweepFirstLevel = 3;   // and the measure starts at this level

// kSparseSweepFirstLevel for a sparse sweep (a median gap of kSparseSweepGapPx or more), else 1.
inline int focus_first_level_for_gap(double median_gap_px) {
  return median_gap_px >= kSparseSweepGapPx ? kSparseSweepFirstLevel : 1;
}
inline int focus_first_level_for_sweep(const BlurProfile& blur, const std::vector<double>& plane_distances_m) {
  return focus_first_level_for_gap(median_plane_gap_px(blur, plane_distances_m));
}

}  // namespace focusdepth
