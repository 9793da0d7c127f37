#include "offline/sweep_depth.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "config/config_error.hpp"
#include "depth/depth_estimator.hpp"
#include "depth/focus_breathing.hpp"

namespace focusdepth {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

cv::Mat upsample_nearest(const cv::Mat& grid, cv::Size size, int stride) {
  CV_Assert(grid.type() == CV_32FC1 && stride >= 1 && !grid.empty());
  cv::Mat out(size, CV_32F);
  std::vector<int> col(size.width);
  for (int x = 0; x < size.width; ++x) col[x] = std::min(x / stride, grid.cols - 1);
  for (int y = 0; y < size.height; ++y) {
    const float* src = grid.ptr<float>(std::min(y / stride, grid.rows - 1));
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) dst[x] = src[col[x]];
  }
  return out;
}

cv::Mat rejected_depth(const DepthMap& full, const DepthThreshold& threshold, int num_planes, bool reject_end_peaks) {
  cv::Mat out = full.depth.clone();
  for (int r = 0; r < out.rows; ++r) {
    float* d = out.ptr<float>(r);
    const float* s2 = full.sigma2.ptr<float>(r);
    const float* p = full.peak_index.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c)
      if (!threshold.accepts(s2[c], d[c]) || (reject_end_peaks && is_end_peak(p[c], num_planes)))
        d[c] = std::numeric_limits<float>::quiet_NaN();
  }
  return out;
}

SweepDepth estimate_sweep_depth(int num_planes, const FrameSource& frames, const std::vector<double>& distances_m,
                                const SweepDepthOptions& options) {
  const auto t_start = Clock::now();
  if (num_planes < 1) throw std::invalid_argument("estimate_sweep_depth: a sweep needs at least one plane");
  options.focus.validate();
  auto measure = make_focus_measure(options.focus);
  const DepthMethod method = options.method_for(num_planes, !distances_m.empty());
  // Checked before any frame is loaded: a model fit without distances or optics, or with fewer frames than it has
  // parameters, is one clear error and no output.
  if (auto why = depth_method_unusable(method, num_planes, !distances_m.empty(), options.optics.has_value())) {
    const char* hint = distances_m.empty() ? " (use --method heisenberg for frame-index depth)"
                       : method == DepthMethod::model && !options.optics
                           ? " (an optics: block in the sweep, or a calibration)"
                           : "";
    throw InputError(*why + hint);
  }
  std::optional<DepthEstimator> acc;
  SweepDepth out;
  out.stride = options.focus.stride;
  out.num_planes = num_planes;
  cv::Mat fm;
  // Focus breathing (focus_breathing.hpp): each frame is brought to the first plane's geometry before its measure,
  // so the measure's window covers the same scene in every frame (resampling the measure instead, as depth_fit
  // does, leaves the windowed measure's response to the texture's scale: a 2 m checkerboard 5 % too near on
  // optics B). The estimator then gets maps already in that geometry.
  std::optional<OpticsParams> estimator_optics = options.optics;
  if (estimator_optics) estimator_optics->breathing = false;
  FocusBreathingCorrection breathing;
  double load_ms = 0, focus_ms = 0, acc_ms = 0;
  for (int plane = 1; plane <= num_planes; ++plane) {
    auto t0 = Clock::now();
    const cv::Mat loaded = frames.load(plane);
    load_ms += ms_since(t0);
    try {
      t0 = Clock::now();
      if (plane == 1 && !loaded.empty())
        breathing = FocusBreathingCorrection(options.optics, distances_m, loaded.size(), 1, loaded.size());
      const cv::Mat& frame = breathing.frame(plane, loaded);
      measure->compute(frame, fm);
      if (options.observe_focus_map) options.observe_focus_map(plane, fm);
      focus_ms += ms_since(t0);
      t0 = Clock::now();
      if (!acc) {
        out.frame_size = frame.size();
        acc.emplace(method, fm.size(), num_planes, distances_m, estimator_optics, options.model, options.refine,
                    options.reject_end_peaks);
      }
      acc->add(plane, fm, options.all_in_focus ? frame : cv::Mat());
      acc_ms += ms_since(t0);
    } catch (const InputError& e) {
      throw InputError(frames.name(plane) + ": " + e.what());
    }
  }
  auto t0 = Clock::now();
  out.grid = acc->finish(options.threshold);
  out.grid.depth = filter_depth(out.grid.depth, options.filter);
  out.timings.finish = ms_since(t0);
  out.depth = upsample_nearest(out.grid.depth, out.frame_size, out.stride);
  out.confidence = upsample_nearest(out.grid.confidence, out.frame_size, out.stride);
  if (options.all_in_focus) out.all_in_focus = acc->all_in_focus();
  if (const FocusCurveFitMap* fits = acc->model_fits()) out.model_fits = *fits;
  if (breathing.active()) out.breathing_center_px = breathing.optical_center_px();
  out.timings.load_per_frame = load_ms / num_planes;
  out.timings.focus_per_frame = focus_ms / num_planes;
  out.timings.accumulate_per_frame = acc_ms / num_planes;
  out.timings.total = ms_since(t_start);
  return out;
}

}  // namespace focusdepth
