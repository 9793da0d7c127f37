#include "offline/depth_outputs.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

#include "io/depth_colormap.hpp"

namespace focusdepth {

ValueRange finite_value_range(const cv::Mat& m) {
  std::vector<float> v;
  v.reserve(m.total());
  for (int r = 0; r < m.rows; ++r) {
    const float* p = m.ptr<float>(r);
    for (int c = 0; c < m.cols; ++c)
      if (std::isfinite(p[c])) v.push_back(p[c]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return {nan, nan, nan};
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double median = *mid;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, median, *hi};
}

double beyond_sweep_fraction(const cv::Mat& depth) {
  if (depth.empty()) return 0.0;
  std::size_t beyond = 0;
  for (int r = 0; r < depth.rows; ++r) {
    const float* p = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) beyond += std::isinf(p[c]) && p[c] > 0 ? 1 : 0;
  }
  return static_cast<double>(beyond) / static_cast<double>(depth.total());
}

namespace {
// DepthThreshold::to_string() prints 17 digits (exact round trip); a console line wants the short form.
std::string threshold_text(const DepthThreshold& t) {
  char b[64];
  switch (t.kind) {
    case DepthThreshold::Kind::fixed: std::snprintf(b, sizeof b, "fixed:%g", t.value); return b;
    case DepthThreshold::Kind::variable: std::snprintf(b, sizeof b, "variable:%g,%g", t.slope, t.shift); return b;
    case DepthThreshold::Kind::automatic: return "auto";
    case DepthThreshold::Kind::none: break;
  }
  return "none";
}
}  // namespace

std::string describe(const SweepDepthOptions& o) {
  std::ostringstream s;
  s << (o.method ? depth_method_name(*o.method) : std::string("default method"));
  if (o.method == DepthMethod::model)
    s << " (" << (o.model.response ? "measured" : focus_curve_kernel_name(o.model.kernel)) << ")";
  if (o.calibration) s << ", calibration " << o.calibration->path;
  s << ", " << focus_measure_kind_name(o.focus.kind);
  if (o.focus.kind == FocusMeasureKind::vwc) {
    s << " levels ";
    if (o.focus.first_level > 1) s << o.focus.first_level << "-";  // "levels 3-4": the first measured level on
    s << o.focus.first_level + o.focus.levels - 1 << " " << wavelet_name(o.focus.wavelet);
  }
  s << " window " << o.focus.window << " stride " << o.focus.stride << ", threshold " << threshold_text(o.threshold)
    << (o.threshold.kind != DepthThreshold::Kind::none && o.reject_end_peaks ? " + end peaks" : "")
    << (o.refine ? "" : ", no refinement");
  if (o.filter.active()) s << ", filter " << o.filter.to_string();
  return s.str();
}

void stage_depth_outputs(AtomicOutputDir& out, const SweepDepth& r, const SweepDepthOptions& options,
                         const std::string& source) {
  out.write_image("depth.tiff", r.depth);
  out.write_image("confidence.tiff", r.confidence);
  // σ² at frame resolution, for choosing a --threshold (normalised: flat curve = 1)
  out.write_image("sigma2.tiff", upsample_nearest(r.grid.sigma2, r.frame_size, r.stride));
  DepthColormapStyle style;
  style.metric = r.grid.metric;
  out.write_image("depth.png", render_depth_colormap(r.depth, style));
  if (!r.all_in_focus.empty()) out.write_image("all_in_focus.png", r.all_in_focus);

  const ValueRange range = finite_value_range(r.depth);
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::Comment("focusdepth depth: what depth.tiff holds");
  y << YAML::BeginMap;
  y << YAML::Key << "source" << YAML::Value << source;
  y << YAML::Key << "units" << YAML::Value << (r.grid.metric ? "m" : "frame_index");
  y << YAML::Key << "width" << YAML::Value << r.frame_size.width;
  y << YAML::Key << "height" << YAML::Value << r.frame_size.height;
  y << YAML::Key << "coverage" << YAML::Value << r.grid.coverage;  // finite depths
  y << YAML::Key << "beyond_sweep" << YAML::Value << beyond_sweep_fraction(r.grid.depth);  // +inf in depth.tiff
  if (std::isfinite(range.median)) {
    y << YAML::Key << "depth_min" << YAML::Value << range.min;
    y << YAML::Key << "depth_median" << YAML::Value << range.median;
    y << YAML::Key << "depth_max" << YAML::Value << range.max;
  }
  y << YAML::Key << "method" << YAML::Value << describe(options);
  // Which frame's geometry the images are in: with the focus breathing corrected, the first plane's (each frame's
  // measure scaled about the optical centre to it); otherwise each frame's own, which are then all the same.
  y << YAML::Key << "geometry" << YAML::Value << (r.breathing_center_px ? "first_frame" : "as_recorded");
  if (r.breathing_center_px) {
    y << YAML::Key << "breathing" << YAML::Value << YAML::BeginMap << YAML::Key << "corrected" << YAML::Value << true
      << YAML::Key << "reference_plane" << YAML::Value << 1 << YAML::Key << "optical_center_px" << YAML::Value
      << YAML::Flow << YAML::BeginSeq << r.breathing_center_px->x << r.breathing_center_px->y << YAML::EndSeq
      << YAML::EndMap;
  }
  y << YAML::EndMap;
  out.write_text("depth.yaml", std::string(y.c_str()) + "\n");
}

void print_depth_summary(std::ostream& os, const SweepDepth& r) {
  const ValueRange range = finite_value_range(r.depth);
  const auto flags = os.flags();
  os << std::fixed << std::setprecision(1) << "coverage " << 100.0 * r.grid.coverage << " %";
  if (const double beyond = beyond_sweep_fraction(r.grid.depth); beyond > 0) {
    os << " (+ " << 100.0 * beyond << " % beyond the sweep)";
  }
  if (std::isfinite(range.median)) {
    const char* unit = r.grid.metric ? " m" : "";
    os << std::setprecision(r.grid.metric ? 2 : 1) << ", depth " << range.min << "–" << range.max << unit
       << " (median " << range.median << unit << ")";
  }
  if (!r.grid.metric) os << " — in frame-index units: the sweep has no focus distances";
  os << "\n";
  const auto& t = r.timings;
  os << std::setprecision(2) << "timing: load " << t.load_per_frame << " ms/frame, focus measure "
     << t.focus_per_frame << " ms/frame, accumulate " << t.accumulate_per_frame << " ms/frame, finish " << t.finish
     << " ms, total " << std::setprecision(0) << t.total << " ms\n";
  os.flags(flags);
}

}  // namespace focusdepth
