#pragma once
// What `focusdepth depth` leaves in its output folder, and the summary it prints.
#include <ostream>
#include <string>

#include "io/atomic_output.hpp"
#include "offline/sweep_depth.hpp"

namespace focusdepth {

// Stages depth.tiff (float32, metres or frame index, NaN unknown), confidence.tiff, sigma2.tiff (normalised σ²,
// for choosing a threshold), depth.png (colour, scale bar),
// all_in_focus.png (when present) and depth.yaml (units, coverage, range, the method used) into `out`.
void stage_depth_outputs(AtomicOutputDir& out, const SweepDepth& result, const SweepDepthOptions& options,
                         const std::string& source);

// Finite minimum, median and maximum of a float map (NaN when it has no finite value).
struct ValueRange {
  double min, median, max;
};
ValueRange finite_value_range(const cv::Mat& m);
// The fraction of cells at +inf: beyond the sweep (a localised focus curve peaking at the far plane, end_peaks.hpp).
double beyond_sweep_fraction(const cv::Mat& depth);

// "coverage 41.3 %, depth 0.95–9.8 m (median 3.2 m)" and the timings, for the console.
void print_depth_summary(std::ostream& os, const SweepDepth& result);

std::string describe(const SweepDepthOptions& options);  // "vwc levels 2 window 16 stride 2 db2, threshold none"

}  // namespace focusdepth
