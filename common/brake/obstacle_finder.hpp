#pragma once
// The nearest obstacle a depth map shows in the region of interest, with enough pixels to believe it.
#include <opencv2/core.hpp>

#include "brake/brake_params.hpp"

namespace focusdepth {

struct Obstacle {
  bool found = false;
  double distance_m = 0;   // valid when found
  int valid_pixels = 0;    // ROI pixels with a finite, confident depth
  int support_pixels = 0;  // pixels at or nearer than distance_m (= the k of ObstacleParams)
};

// depth_m: CV_32F metres, NaN unknown; confidence: CV_32F [0,1] of the same size, or empty (all trusted).
// Throws InputError if the types or sizes do not match.
Obstacle find_nearest_obstacle(const cv::Mat& depth_m, const cv::Mat& confidence, const ObstacleParams& p);

// The ROI in pixels of a map of `size` (at least one pixel).
cv::Rect roi_pixels(cv::Size size, const RoiFraction& roi);

}  // namespace focusdepth
