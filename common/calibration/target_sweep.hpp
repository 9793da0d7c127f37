#pragma once
// One calibration sweep (thesis §3.4.1): a textured target (a checkerboard on a rail) at a known distance, swept
// through a range of active-lens powers, each frame scored by the focus measure. The lens powers are what the lens
// was driven to (or reports), not focal-plane distances: converting powers to planes needs β (eq. 3.11), which is
// what the calibration finds.
#include <opencv2/core.hpp>

#include <vector>

namespace focusdepth {

struct TargetSweep {
  double target_distance_m = 0;         // from the active lens, measured on the rail
  std::vector<double> lens_power_dpt;   // per frame
  std::vector<cv::Mat> focus_maps;      // per frame, CV_32F, all the same size
  cv::Mat target_mask;                  // CV_8U of that size, non-zero where the cell sees the target
};

}  // namespace focusdepth
