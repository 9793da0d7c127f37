#pragma once
// An edge-preserving post-filter of a depth grid: the median of each cell's k×k neighbourhood. Why a median: a
// wrong argmax is an isolated outlier (a texture-poor cell whose curve peaks at the wrong plane), and the median
// replaces it by a depth its neighbours measured, where a mean would smear it and a depth edge alike; a step edge
// survives a median whose window is smaller than the regions on either side.
//
// It runs on the output grid after the rejection, over the kept cells only: an unknown cell (NaN) stays unknown and
// is no neighbour's vote, so the filter neither invents depth nor changes coverage. Beyond the sweep (+inf) is a
// vote farther than every finite depth. A median is unchanged by a monotone map of its values, so it is the same
// in metres, diopters or plane index.
#include <opencv2/core.hpp>

#include <string>

namespace focusdepth {

struct DepthFilter {
  enum class Kind { none, median } kind = Kind::none;
  int size = 0;  // median: the window side in grid cells, odd, kMinSize..kMaxSize
  static constexpr int kMinSize = 3, kMaxSize = 15;

  // "none" | "median:K" (K odd, 3..15). Throws InputError quoting the spec.
  static DepthFilter parse(const std::string& spec);
  std::string to_string() const;  // the spec again, as parse() reads it
  bool active() const { return kind != Kind::none; }
};

// The filtered copy of `depth` (CV_32FC1 on the depth grid); `depth` itself when the filter is none.
cv::Mat filter_depth(const cv::Mat& depth, const DepthFilter& filter);

}  // namespace focusdepth
