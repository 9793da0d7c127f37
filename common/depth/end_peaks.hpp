#pragma once
// The end-peak rule: a cell whose focus curve peaks at the first or last plane of the sweep is cut off by the sweep,
// so the surface may lie outside it (a wall beyond the far plane), or the "peak" is the defocus spread of an edge into
// a flat region, which grows toward the sweep's end. Shared by `focusdepth depth` (with a threshold) and the model
// fit (before fitting, FocusCurveFitOptions::reject_end_peaks).
#include <cmath>
#include <cstddef>
#include <limits>

#include "depth/depth_map.hpp"

namespace focusdepth {

// peak_index: the 1-based (refined) peak plane; NaN (no peak) is not an end peak.
inline bool is_end_peak(float peak_index, int num_planes) {
  return std::isfinite(peak_index) && (peak_index <= 1.0f || peak_index >= static_cast<float>(num_planes));
}

// Sets depth NaN and confidence 0 where the peak is plane 1 or plane num_planes; updates coverage.
inline void reject_sweep_end_peaks(DepthMap& map, int num_planes) {
  std::size_t known = 0;
  for (int r = 0; r < map.depth.rows; ++r) {
    float* d = map.depth.ptr<float>(r);
    float* c = map.confidence.ptr<float>(r);
    const float* p = map.peak_index.ptr<float>(r);
    for (int x = 0; x < map.depth.cols; ++x) {
      if (is_end_peak(p[x], num_planes)) {
        d[x] = std::numeric_limits<float>::quiet_NaN();
        c[x] = 0.0f;
      }
      known += std::isfinite(d[x]) ? 1 : 0;
    }
  }
  map.coverage = map.depth.empty() ? 0.0 : static_cast<double>(known) / static_cast<double>(map.depth.total());
}

}  // namespace focusdepth
