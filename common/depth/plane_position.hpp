#pragma once
// Where a fitted inverse distance falls among a sweep's planes, as a fractional 1-based plane index (linear in
// diopters between the two planes around it): DepthMap::peak_index for the methods that fit a continuous depth.
#include <algorithm>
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

// The same, walking from plane `near` (1-based), where u is expected: a refined peak lies near its argmax, so this
// costs a few steps instead of a scan of the sweep (finish() asks once per cell).
inline double fractional_plane_index_near(const std::vector<double>& plane_dpt, double u, int near) {
  const int n = static_cast<int>(plane_dpt.size());
  if (n < 2) return 1.0;
  const bool rising = plane_dpt.back() > plane_dpt.front();
  const auto before = [&](int k) {  // u lies before plane k (0-based) along the sweep
    const double a = plane_dpt[static_cast<std::size_t>(k)];
    return rising ? u < a : u > a;
  };
  int k = std::clamp(near - 1, 0, n - 2);  // the interval between planes k and k+1
  while (k > 0 && before(k)) --k;
  while (k < n - 2 && !before(k + 1)) ++k;
  const double a = plane_dpt[static_cast<std::size_t>(k)], b = plane_dpt[static_cast<std::size_t>(k + 1)];
  return static_cast<double>(k + 1) + std::clamp((u - a) / (b - a), 0.0, 1.0);
}

}  // namespace focusdepth
