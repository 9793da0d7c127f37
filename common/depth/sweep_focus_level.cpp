#include "depth/sweep_focus_level.hpp"

#include <algorithm>
#include <cmath>

namespace focusdepth {

double median_plane_gap_px(const BlurProfile& blur, const std::vector<double>& plane_distances_m) {
  if (plane_distances_m.size() < 2) return 0.0;
  std::vector<double> gaps;
  for (std::size_t k = 1; k < plane_distances_m.size(); ++k)
    gaps.push_back(blur.scale_px_per_dpt * std::abs(1.0 / plane_distances_m[k] - 1.0 / plane_distances_m[k - 1]));
  const auto mid = gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2);
  std::nth_element(gaps.begin(), mid, gaps.end());
  return *mid;
}

}  // namespace focusdepth
