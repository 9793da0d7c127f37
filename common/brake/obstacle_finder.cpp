#include "brake/obstacle_finder.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "config/config_error.hpp"

namespace focusdepth {

cv::Rect roi_pixels(cv::Size size, const RoiFraction& roi) {
  const int x0 = std::clamp(static_cast<int>(std::floor(roi.x0 * size.width)), 0, std::max(0, size.width - 1));
  const int y0 = std::clamp(static_cast<int>(std::floor(roi.y0 * size.height)), 0, std::max(0, size.height - 1));
  const int x1 = std::clamp(static_cast<int>(std::ceil(roi.x1 * size.width)), x0 + 1, std::max(1, size.width));
  const int y1 = std::clamp(static_cast<int>(std::ceil(roi.y1 * size.height)), y0 + 1, std::max(1, size.height));
  return {x0, y0, x1 - x0, y1 - y0};
}

Obstacle find_nearest_obstacle(const cv::Mat& depth_m, const cv::Mat& confidence, const ObstacleParams& p) {
  if (depth_m.empty() || depth_m.type() != CV_32F) throw InputError("depth map: expected a non-empty CV_32F image");
  if (!confidence.empty() && (confidence.type() != CV_32F || confidence.size() != depth_m.size())) {
    throw InputError("depth map: confidence must be CV_32F of the depth's size");
  }
  const cv::Rect r = roi_pixels(depth_m.size(), p.roi);
  Obstacle o;
  o.roi_pixels = r.area();
  std::vector<float>& valid = o.depths_m;
  valid.reserve(static_cast<std::size_t>(r.area()));
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* d = depth_m.ptr<float>(y);
    const float* c = confidence.empty() ? nullptr : confidence.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (!(d[x] > 0.0f)) continue;  // NaN, <= 0 and -inf: unknown
      if (c && !(c[x] >= p.min_confidence)) continue;
      // Beyond max_range_m (or beyond the sweep, +inf) is far: observed free, never an obstacle.
      if (d[x] > p.max_range_m) {
        ++o.far_pixels;
      } else {
        valid.push_back(d[x]);
      }
    }
  }
  std::sort(valid.begin(), valid.end());
  o.valid_pixels = static_cast<int>(valid.size());
  const auto by_fraction = static_cast<int>(std::ceil(p.outlier_fraction * static_cast<double>(valid.size())));
  const int k = std::max({p.min_pixels, by_fraction, 1});
  if (o.valid_pixels < k) return o;
  // The k-th nearest depth: the nearest distance that k pixels agree is at least that close.
  o.found = true;
  o.distance_m = valid[static_cast<std::size_t>(k - 1)];
  o.support_pixels = k;
  return o;
}

int Obstacle::free_pixels(double beyond_m) const {
  const auto first_beyond = std::upper_bound(depths_m.begin(), depths_m.end(), beyond_m);
  return far_pixels + static_cast<int>(depths_m.end() - first_beyond);
}

}  // namespace focusdepth
