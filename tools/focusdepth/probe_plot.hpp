#pragma once
// `focusdepth depth SWEEP.yaml -o DIR --probe X,Y`: why one pixel got the depth it got, or none. The focus measure of
// the pixel's cell over the sweep's planes (x in diopters with focus distances, blur being symmetric there; plane
// index without), the method's fit (gauss: the weighted log-parabola; model: the fitted focus-curve model;
// heisenberg: the refined peak, centroid or Gaussian vertex), the chosen depth as a vertical line, and when the
// estimator rejected the cell the rule that did (fixed or variable σ² bound, auto's peak-over-floor or spread test,
// the end-peak rule, the model's fit tests).
//
// The verdict is the estimator's own (the depth map at that cell); the probe only recomputes the figures the rules
// compare, from the same curve, to say which rule it was.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "offline/sweep_depth.hpp"

namespace focusdepth {

// "X,Y" (pixels of the frame, integers >= 0); InputError quoting it otherwise.
cv::Point parse_probe_pixel(const std::string& text);

struct ProbeReport {
  cv::Point pixel, cell;  // cell: on the focus-measure grid
  DepthMethod method = DepthMethod::heisenberg;
  bool metric = false;                // axis in diopters (else plane index)
  std::vector<double> axis, fm;       // one per plane, plane order
  double depth = 0;                   // the map's value: finite, NaN (rejected / no peak) or +inf (beyond the sweep)
  double sigma2 = 0, peak_index = 0;  // the map's
  double candidate = 0;               // the peak's position on the axis (what the depth would be), NaN without a peak
  bool accepted = false;
  std::string verdict;               // "accepted: ..." or "rejected: <the rule and its figures>"
  std::vector<double> fit_x, fit_y;  // the method's fitted curve on the axis; empty for heisenberg
  std::string fit_name;
};

// Collects one pixel's focus curve while estimate_sweep_depth runs (give observer() as
// SweepDepthOptions::observe_focus_map), then explains the result.
class FocusCurveProbe {
 public:
  FocusCurveProbe(cv::Point pixel, int stride);
  std::function<void(int plane, const cv::Mat& fm)> observer();
  // InputError when the pixel lies outside result.frame_size.
  ProbeReport report(const SweepDepth& result, const std::vector<double>& distances_m,
                     const SweepDepthOptions& options) const;

 private:
  cv::Point pixel_;
  int stride_;
  cv::Point cell_{-1, -1};
  std::vector<double> fm_;
};

// "probe (320,240) cell (160,120): heisenberg, accepted: depth 2.013 m (sigma2 0.012, threshold auto)"
std::string probe_summary(const ProbeReport& report);

inline constexpr int kProbePlotWidth = 900, kProbePlotHeight = 520;
// CV_8UC3, kProbePlotWidth × kProbePlotHeight.
cv::Mat draw_probe_plot(const ProbeReport& report);

}  // namespace focusdepth
