#include "depth/plane_distances.hpp"

#include <cmath>

namespace focusdepth {

std::optional<std::string> check_plane_distances(const std::vector<double>& distance_m, int num_planes) {
  if (distance_m.empty()) return std::nullopt;
  if (distance_m.size() != static_cast<std::size_t>(num_planes)) {
    return std::to_string(distance_m.size()) + " focus distances for " + std::to_string(num_planes) + " planes";
  }
  for (std::size_t i = 0; i < distance_m.size(); ++i) {
    if (!(distance_m[i] > 0) || !std::isfinite(distance_m[i])) {
      return "plane " + std::to_string(i + 1) + ": focus distance " + std::to_string(distance_m[i]) +
             " m is not positive and finite";
    }
  }
  const bool rising = distance_m.size() < 2 || distance_m[1] > distance_m[0];
  for (std::size_t i = 1; i < distance_m.size(); ++i) {
    if (rising ? !(distance_m[i] > distance_m[i - 1]) : !(distance_m[i] < distance_m[i - 1])) {
      return "plane " + std::to_string(i + 1) + ": focus distances are not strictly monotonic in plane order";
    }
  }
  return std::nullopt;
}

}  // namespace focusdepth
