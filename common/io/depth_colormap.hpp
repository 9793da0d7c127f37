#pragma once
// A depth map as a picture for people: colour-mapped (near = warm), unknown (NaN) pixels black, beyond the sweep
// (+inf) grey, and a scale bar with tick labels in metres (or frame-index units) under the map and a caption naming
// black and grey, so a PNG read on its own still says what it shows.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <limits>
#include <string>

namespace focusdepth {

struct DepthColormapStyle {
  // Range shown; NaN = the finite range of the map itself.
  double min_value = std::numeric_limits<double>::quiet_NaN();
  double max_value = std::numeric_limits<double>::quiet_NaN();
  bool metric = true;                       // label "depth [m]" or "frame index"
  int colormap = cv::COLORMAP_TURBO;
  bool near_is_warm = true;                 // reverse the colour map so small depths are red
};

// depth: single-channel CV_32F. Returns CV_8UC3 (BGR): the map with a scale bar below it.
cv::Mat render_depth_colormap(const cv::Mat& depth, const DepthColormapStyle& style = {});

// "Nice" tick positions (1, 2, 5 × 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

}  // namespace focusdepth
