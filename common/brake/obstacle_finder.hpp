#pragma once
// The nearest obstacle a depth map shows in the region of interest, with enough pixels to believe it, and how much of
// the region is observed free beyond a distance (CLEAR needs free space seen, not merely no obstacle seen).
#include <opencv2/core.hpp>

#include <vector>

#include "brake/brake_params.hpp"

namespace focusdepth {

struct Obstacle {
  bool found = false;
  double distance_m = 0;   // valid when found
  int valid_pixels = 0;    // ROI pixels with a finite, confident depth within max_range_m
  int support_pixels = 0;  // pixels at or nearer than distance_m (= the k of ObstacleParams)
  int roi_pixels = 0;      // all pixels of the ROI
  int far_pixels = 0;      // confident pixels observed beyond max_range_m or beyond the sweep (+inf)
  std::vector<float> depths_m;  // the valid_pixels' depths, ascending

  // ROI pixels positively observed farther than `beyond_m`: far_pixels plus valid depths beyond it.
  int free_pixels(double beyond_m) const;
};

// depth_m: CV_32F metres, NaN unknown, +inf beyond the sweep (observed free); confidence: CV_32F [0,1] of the same
// size, or empty (all trusted). Depths <= 0, -inf, and pixels whose confidence is NaN or below min_confidence are
// unknown: neither obstacle nor free space. Throws InputError if the types or sizes do not match.
Obstacle find_nearest_obstacle(const cv::Mat& depth_m, const cv::Mat& confidence, const ObstacleParams& p);

// The ROI in pixels of a map of `size` (at least one pixel).
cv::Rect roi_pixels(cv::Size size, const RoiFraction& roi);

}  // namespace focusdepth
