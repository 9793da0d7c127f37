#pragma once
// Where a fitted inverse distance falls among a sweep's planes, as a fractional 1-based plane index (linear in
// diopters between the two planes around it): DepthMap::peak_index for the methods that fit a continuous depth.
#include <cmath>
#include <cstddef>
#include <vector>

namespace focusdepth {

// plane_dpt: the planes' diopters in plane order, monotonic, at least 2. A u outside the sweep gives the nearer end.
inline double fractional_plane_index(const std::vector<double>& plane_dpt, double u) {
  for (std::size_t k = 0; k + 1 < plane_dpt.size(); ++k) {
    if ((u - plane_dpt[k]) * (u - plane_dpt[k + 1]) <= 0) {
      return static_cast<double>(k + 1) + (u - plane_dpt[k]) / (plane_dpt[k + 1] - plane_dpt[k]);
    }
  }
  return std::abs(u - plane_dpt.front()) < std::abs(u - plane_dpt.back()) ? 1.0
                                                                         : static_cast<double>(plane_dpt.size());
}

}  // namespace focusdepth
