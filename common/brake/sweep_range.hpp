#pragma once
// How far a sweep can show an obstacle. A surface beyond the sweep peaks at its far plane and reads +inf (observed
// free); so may one between the last two planes (its argmax can fall on either), so the range that is certain to
// give an obstacle a finite depth ends at the second-farthest plane.
#include <algorithm>
#include <limits>
#include <vector>

namespace focusdepth {

// The second-largest of the planes' distances; NaN with fewer than two planes (nothing known).
inline double sweep_visible_range_m(std::vector<double> distances_m) {
  if (distances_m.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(distances_m.begin(), distances_m.end() - 2, distances_m.end());
  return distances_m[distances_m.size() - 2];
}

}  // namespace focusdepth
