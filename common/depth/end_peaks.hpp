#pragma once
// The end-peak rule: a cell whose focus curve peaks at the first or last plane of the sweep is cut off by the sweep,
// so the surface may lie outside it (a wall beyond the far plane), or the "peak" is the defocus spread of an edge into
// a flat region, which grows toward the sweep's end. Shared by `focusdepth depth` (with a threshold) and the model
// fit (before fitting, FocusCurveFitOptions::reject_end_peaks).
//
// A localised curve (one the threshold accepts) that peaks at the FAR end is positive evidence that the surface is
// farther than the far plane: its depth becomes +inf ("beyond the sweep"), which brake_monitor counts as free space
// seen. One that peaks at the NEAR end stays NaN (unknown): an obstacle nearer than the near plane must not read as
// anything but unknown.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "depth/depth_map.hpp"
#include "depth/depth_threshold.hpp"

namespace focusdepth {

// peak_index: the 1-based (refined) peak plane; NaN (no peak) is not an end peak.
inline bool is_end_peak(float peak_index, int num_planes) {
  return std::isfinite(peak_index) && (peak_index <= 1.0f || peak_index >= static_cast<float>(num_planes));
}

// The fraction of cells with a finite depth (+inf, beyond the sweep, is not counted: coverage is what has a depth).
inline double finite_coverage(const cv::Mat& depth) {
  if (depth.empty()) return 0.0;
  std::size_t known = 0;
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    for (int x = 0; x < depth.cols; ++x) known += std::isfinite(d[x]) ? 1 : 0;
  }
  return static_cast<double>(known) / static_cast<double>(depth.total());
}

// Sets depth NaN and confidence 0 where the peak is plane 1 or plane num_planes; updates coverage.
inline void reject_sweep_end_peaks(DepthMap& map, int num_planes) {
  for (int r = 0; r < map.depth.rows; ++r) {
    float* d = map.depth.ptr<float>(r);
    float* c = map.confidence.ptr<float>(r);
    const float* p = map.peak_index.ptr<float>(r);
    for (int x = 0; x < map.depth.cols; ++x) {
      if (is_end_peak(p[x], num_planes)) {
        d[x] = std::numeric_limits<float>::quiet_NaN();
        c[x] = 0.0f;
      }
    }
  }
  map.coverage = finite_coverage(map.depth);
}

// The end-peak rule with the far end told apart (metric maps; distances_m of all num_planes planes, sweep order): a cell
// peaking at the far plane whose σ² the threshold accepts (at the far plane's distance) becomes +inf with the
// Heisenberg confidence 1 − √σ²; every other end peak NaN with confidence 0. Without distances, as
// reject_sweep_end_peaks. Updates coverage (finite depths only).
inline void mark_sweep_end_peaks(DepthMap& map, int num_planes, const std::vector<double>& distances_m,
                                 const DepthThreshold& threshold) {
  const int n = num_planes;
  if (!map.metric || n < 2 || distances_m.size() != static_cast<std::size_t>(n)) {
    reject_sweep_end_peaks(map, n);
    return;
  }
  const bool far_is_last = distances_m.back() > distances_m.front();
  const double far_m = far_is_last ? distances_m.back() : distances_m.front();
  for (int r = 0; r < map.depth.rows; ++r) {
    float* d = map.depth.ptr<float>(r);
    float* c = map.confidence.ptr<float>(r);
    const float* p = map.peak_index.ptr<float>(r);
    const float* s2 = map.sigma2.ptr<float>(r);
    for (int x = 0; x < map.depth.cols; ++x) {
      if (!is_end_peak(p[x], n)) continue;
      const bool at_far_end = far_is_last ? p[x] >= static_cast<float>(n) : p[x] <= 1.0f;
      // The automatic rule needs the curve, which only the estimator had: its verdict is the depth it left.
      const bool accepted =
          threshold.kind == DepthThreshold::Kind::automatic ? !std::isnan(d[x]) : threshold.accepts(s2[x], far_m);
      if (at_far_end && accepted) {
        d[x] = std::numeric_limits<float>::infinity();
        c[x] = static_cast<float>(std::clamp(1.0 - std::sqrt(static_cast<double>(s2[x])), 0.0, 1.0));
      } else {
        d[x] = std::numeric_limits<float>::quiet_NaN();
        c[x] = 0.0f;
      }
    }
  }
  map.coverage = finite_coverage(map.depth);
}

}  // namespace focusdepth
