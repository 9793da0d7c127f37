#pragma once
// Depth from one focal sweep, streaming: each frame is fetched, scored by the focus measure and folded into the
// Heisenberg accumulator before the next is fetched, so only one frame (and the accumulator's state) is ever held.
// Shared by `focusdepth depth` (frames from files) and `focusdepth eval` (frames from the simulator).
#include <opencv2/core.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_file.hpp"
#include "depth/depth_filter.hpp"
#include "depth/depth_map.hpp"
#include "depth/end_peaks.hpp"
#include "depth/depth_method.hpp"
#include "depth/depth_threshold.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "focus/focus_measure.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

struct SweepDepthOptions {
  FocusMeasureParams focus;
  DepthThreshold threshold;
  bool refine = true;
  bool all_in_focus = true;  // keep the sharpest pixels too (costs a frame-sized buffer)
  // With a threshold, also reject cells whose peak is the first or last plane: that curve is cut off by the sweep,
  // so the surface may lie outside it (a wall beyond the far plane), or the "peak" is the defocus spread of an edge
  // into a flat region, which grows toward the sweep's end.
  bool reject_end_peaks = true;
  // Applied to the depth grid after the rejection (depth_filter.hpp): `--filter median:K`. Off by default: the
  // thesis tables, the robustness table and the services run without it.
  DepthFilter filter;
  // The estimator; empty = choose_depth_method's default (number of planes, distances given, optics given). model and gauss need focus distances, model also
  // the optics (the sweep's optics block, or the scene's); without them estimate_sweep_depth throws InputError.
  std::optional<DepthMethod> method;
  FocusCurveFitOptions model;
  std::optional<OpticsParams> optics;
  // --calibration FILE (calibration_file.hpp): its optics are `optics`, and the model's kernel is its response for
  // the focus measure the sweep runs with (apply_few_frame_focus_defaults picks it).
  std::shared_ptr<const CalibrationFile> calibration;
  // `depth --probe` (probe_plot.hpp): called with every focus map as measured (plane 1..N, the focus-measure grid,
  // after the breathing correction), so one cell's focus curve can be shown without a second pass.
  std::function<void(int plane, const cv::Mat& fm)> observe_focus_map;
  DepthMethod method_for(int num_planes, bool has_distances) const {
    return choose_depth_method(method, num_planes, has_distances, optics.has_value());
  }
};

struct SweepDepthTimings {  // milliseconds
  double load_per_frame = 0, focus_per_frame = 0, accumulate_per_frame = 0, finish = 0, total = 0;
};

struct SweepDepth {
  DepthMap grid;           // on the focus-measure grid
  cv::Mat depth;           // frame resolution (nearest-neighbour from the grid), NaN unknown
  cv::Mat confidence;      // frame resolution
  cv::Mat all_in_focus;    // frame type; empty unless asked for
  cv::Size frame_size;
  // Set when the focus breathing was corrected (focus_breathing.hpp): every output is then in the first plane's
  // geometry, scaled about this optical centre.
  std::optional<cv::Point2d> breathing_center_px;
  int num_planes = 0;
  int stride = 1;
  FocusCurveFitMap model_fits;  // the model method's per-cell fits (grid size); empty maps for the other methods
  SweepDepthTimings timings;
};

// The frames of a sweep, fetched one at a time. load(plane) returns plane 1..N (single channel, CV_8U/CV_16U/CV_32F)
// or throws InputError naming it; name(plane) is how messages about that plane's frame name it.
struct FrameSource {
  std::function<cv::Mat(int plane)> load;
  std::function<std::string(int plane)> name;
};

// distances_m: one per plane in plane order, or empty for frame-index units.
SweepDepth estimate_sweep_depth(int num_planes, const FrameSource& frames, const std::vector<double>& distances_m,
                                const SweepDepthOptions& options);

// The depth grid of `map` as `threshold` (and, if asked, the end-peak rule) would leave it: for trying several
// rejections on one full-coverage result without another pass over the frames.
cv::Mat rejected_depth(const DepthMap& full, const DepthThreshold& threshold, int num_planes, bool reject_end_peaks);

// Nearest-neighbour from a stride-s grid to `size`: pixel (y, x) takes cell (y / s, x / s), clamped to the grid
// (FocusMeasureParams: cell (r, c) covers pixels [r·s, (r+1)·s)). NaN stays NaN.
cv::Mat upsample_nearest(const cv::Mat& grid, cv::Size size, int stride);

}  // namespace focusdepth
