#include "focusdepth/probe_plot.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "config/config_error.hpp"
#include "depth/end_peaks.hpp"
#include "depth/model/focus_curve_fitter.hpp"
#include "depth/peak_moments.hpp"
#include "optics/two_lens_optics.hpp"
#include "focusdepth/plot_canvas.hpp"

namespace focusdepth {
namespace {

constexpr int kFitSamples = 200;  // points of a fitted curve across the sweep

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// The peak's position on the axis from a 1-based fractional plane index: linear between the planes around it (in
// diopters with distances, as plane_position.hpp places it).
double axis_at_plane(const std::vector<double>& axis, double plane) {
  if (!std::isfinite(plane) || axis.empty()) return NAN;
  const double i = std::clamp(plane - 1.0, 0.0, static_cast<double>(axis.size() - 1));
  const auto k = static_cast<std::size_t>(std::min(std::floor(i), static_cast<double>(axis.size() - 1)));
  if (k + 1 >= axis.size()) return axis.back();
  return axis[k] + (i - static_cast<double>(k)) * (axis[k + 1] - axis[k]);
}

// The peak moments of one curve as HeisenbergAccumulator keeps them (peak_moments.hpp): q = (fm / max)^8, each plane
// weighted by half the gap to each neighbour on the axis, abscissa centred on the axis's middle.
PeakMoments curve_moments(const std::vector<double>& axis, const std::vector<double>& fm, double max) {
  PeakMoments m;
  const int n = static_cast<int>(axis.size());
  const double mid = 0.5 * (axis.front() + axis.back());
  for (int i = 0; i < n; ++i) {
    const auto at = [&](int j) { return axis[static_cast<std::size_t>(std::clamp(j, 0, n - 1))]; };
    const double w = n == 1 ? 1.0 : 0.5 * std::abs(at(i + 1) - at(i - 1));
    const double q = std::pow(fm[static_cast<std::size_t>(i)] / max, kPeakPower);
    const double x = at(i) - mid;
    m.mass += w * q;
    m.first += w * x * q;
    m.second += w * x * x * q;
  }
  return m;
}

// The gauss method's fit on one curve (log_parabola_accumulator.hpp): ln fm ≈ c0 + c1 x + c2 x² weighted by fm²,
// x the diopters scaled to [−1, 1]. Returns the fitted curve on the axis (empty when the system is singular) and
// whether it has a peak inside the sweep.
struct LogParabola {
  std::vector<double> x, y;
  bool peak = false, inside = false;
};
LogParabola log_parabola(const std::vector<double>& dpt, const std::vector<double>& fm) {
  const double lo = std::min(dpt.front(), dpt.back()), hi = std::max(dpt.front(), dpt.back());
  const double centre = 0.5 * (lo + hi), half = std::max(0.5 * (hi - lo), 1e-12);
  cv::Matx33d a = cv::Matx33d::zeros();
  cv::Vec3d b(0, 0, 0);
  for (std::size_t i = 0; i < dpt.size(); ++i) {
    if (!(fm[i] > 0)) continue;
    const double x = (dpt[i] - centre) / half, w = fm[i] * fm[i], l = std::log(fm[i]);
    const double p[3] = {1, x, x * x};
    for (int r = 0; r < 3; ++r) {
      b[r] += w * p[r] * l;
      for (int c = 0; c < 3; ++c) a(r, c) += w * p[r] * p[c];
    }
  }
  LogParabola out;
  cv::Vec3d c;
  if (!cv::solve(a, b, c, cv::DECOMP_LU)) return out;
  out.peak = c[2] < 0;
  out.inside = out.peak && std::abs(-c[1] / (2 * c[2])) <= 1.0;
  for (int k = 0; k <= kFitSamples; ++k) {
    const double x = -1.0 + 2.0 * k / kFitSamples;
    out.x.push_back(centre + x * half);
    out.y.push_back(std::exp(c[0] + c[1] * x + c[2] * x * x));
  }
  return out;
}

struct ModelRefit {
  FocusCurveFit fit;
  std::vector<double> x, y;
  double max_stderr_dof = 0, stderr_dof = 0, min_explained = 0, min_snr = 0;
};
// The model's fit of this cell again, with the width the map's fit used (its shared width): the same data and
// width give the same fit, and this one keeps every figure the acceptance tests compare.
ModelRefit refit_model(const std::vector<double>& distances, const std::vector<double>& fm,
                       const SweepDepthOptions& options, double width_px, double start_dpt) {
  OpticsParams optics = options.optics.value_or(OpticsParams{});
  optics.breathing = false;  // the curve is in the first plane's geometry already
  FocusCurveFitOptions o = with_known_width(options.model);
  o.fixed_width_px = width_px;
  o.shared_width = false;
  o.threads = 1;
  const FocusCurveFitter fitter(TwoLensOptics(optics), distances, o);
  ModelRefit r;
  r.fit = std::isfinite(start_dpt) ? fitter.fit(fm, start_dpt) : fitter.fit(fm);
  r.stderr_dof = r.fit.stderr_dpt * fitter.model().blur().scale_px_per_dpt;
  r.max_stderr_dof = o.max_stderr_dof;
  r.min_explained = o.min_explained;
  r.min_snr = o.min_snr;
  const auto& dpt = fitter.plane_dpt();
  const double lo = std::min(dpt.front(), dpt.back()), hi = std::max(dpt.front(), dpt.back());
  for (int k = 0; k <= kFitSamples; ++k) {
    const double u = lo + (hi - lo) * k / kFitSamples;
    r.x.push_back(u);
    r.y.push_back(fitter.model().evaluate(u, r.fit.params));
  }
  return r;
}

std::vector<std::string> model_fit_reasons(const ModelRefit& r) {
  std::vector<std::string> why;
  const FocusCurveFit& f = r.fit;
  if (!(f.params.gain > 0)) why.push_back("model fit is a dip, not a peak (gain <= 0)");
  if (f.at_bound) why.push_back("model fit stopped at a bound of the sweep or of the width");
  if (f.explained < r.min_explained)
    why.push_back(fmt("model fit explains %.2f of the curve < %.2f", f.explained, r.min_explained));
  if (f.snr < r.min_snr) why.push_back(fmt("model fit snr %.1f < %.1f", f.snr, r.min_snr));
  if (!(r.stderr_dof <= r.max_stderr_dof))
    why.push_back(fmt("model depth standard error %.2f > %.2f depth-of-field units", r.stderr_dof, r.max_stderr_dof));
  return why;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

std::string depth_text(double depth, bool metric) {
  if (std::isinf(depth)) return "beyond the sweep (+inf)";
  return metric ? fmt("%.3f m", depth) : fmt("%.2f (frame index)", depth);
}

}  // namespace

cv::Point parse_probe_pixel(const std::string& text) {
  int x = -1, y = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d%c", &x, &y, &tail) != 2 || x < 0 || y < 0)
    throw InputError("--probe '" + text + "': expected X,Y (pixel column and row, integers >= 0)");
  return {x, y};
}

FocusCurveProbe::FocusCurveProbe(cv::Point pixel, int stride) : pixel_(pixel), stride_(std::max(1, stride)) {}

std::function<void(int, const cv::Mat&)> FocusCurveProbe::observer() {
  return [this](int plane, const cv::Mat& fm) {
    // Cell (r, c) covers pixels [r·s, (r+1)·s), clamped to the grid (sweep_depth.hpp: upsample_nearest).
    if (cell_.x < 0) cell_ = {std::min(pixel_.x / stride_, fm.cols - 1), std::min(pixel_.y / stride_, fm.rows - 1)};
    if (fm_.size() < static_cast<std::size_t>(plane)) fm_.resize(static_cast<std::size_t>(plane), NAN);
    fm_[static_cast<std::size_t>(plane - 1)] = fm.at<float>(cell_.y, cell_.x);
  };
}

ProbeReport FocusCurveProbe::report(const SweepDepth& result, const std::vector<double>& distances_m,
                                    const SweepDepthOptions& options) const {
  const cv::Size size = result.frame_size;
  if (pixel_.x >= size.width || pixel_.y >= size.height) {
    throw InputError(fmt("--probe %.0f,%.0f: outside the frame", pixel_.x, pixel_.y) + " (" +
                     std::to_string(size.width) + "x" + std::to_string(size.height) + ")");
  }
  ProbeReport r;
  r.pixel = pixel_;
  r.cell = cell_;
  r.method = options.method_for(result.num_planes, !distances_m.empty());
  r.metric = result.grid.metric;
  r.fm = fm_;
  for (int i = 0; i < result.num_planes; ++i)
    r.axis.push_back(r.metric ? 1.0 / distances_m[static_cast<std::size_t>(i)] : i + 1.0);
  r.depth = result.grid.depth.at<float>(cell_);
  r.sigma2 = result.grid.sigma2.at<float>(cell_);
  r.peak_index = result.grid.peak_index.at<float>(cell_);
  r.candidate = axis_at_plane(r.axis, r.peak_index);
  r.accepted = !std::isnan(r.depth);

  const auto top = std::max_element(r.fm.begin(), r.fm.end());
  const double max = *top, floor = *std::min_element(r.fm.begin(), r.fm.end());
  const auto argmax = static_cast<int>(top - r.fm.begin());
  const DepthThreshold t =
      r.method == DepthMethod::heisenberg ? options.threshold : options.threshold.for_sigma2_only();
  const std::string rule = "threshold " + options.threshold.to_string();
  std::vector<std::string> why;

  if (r.method == DepthMethod::gauss && r.metric) {
    const LogParabola p = log_parabola(r.axis, r.fm);
    r.fit_x = p.x;
    r.fit_y = p.y;
    r.fit_name = "gauss: weighted log-parabola";
    if (!p.peak)
      why.push_back("the log-parabola opens upward (no peak)");
    else if (!p.inside)
      why.push_back("the log-parabola's vertex lies outside the sweep");
  }
  const cv::Mat& widths = result.model_fits.width_px;
  const double width = widths.empty() ? NAN : widths.at<float>(cell_);
  if (r.method == DepthMethod::model && std::isfinite(width)) {
    const double start = result.model_fits.inverse_distance_dpt.at<float>(cell_);
    const ModelRefit m = refit_model(distances_m, r.fm, options, width, start);
    r.fit_x = m.x;
    r.fit_y = m.y;
    r.fit_name = fmt("model: fitted focus curve, width %.2f px", width);
    if (!r.accepted) why = model_fit_reasons(m);
  } else if (r.method == DepthMethod::model) {
    r.fit_name = "model: not fitted (rejected before the fit)";
  }

  if (!(max > 0)) {
    r.verdict = "rejected: no texture (the focus measure is 0 at every plane)";
    return r;
  }
  if (r.accepted) {
    r.verdict = "accepted: depth " + depth_text(r.depth, r.metric) + fmt(" (sigma2 %.3f, ", r.sigma2) + rule + ")";
    return r;
  }
  const bool end_peak = argmax == 0 || argmax + 1 == static_cast<int>(r.fm.size()) ||
                        is_end_peak(static_cast<float>(r.peak_index), result.num_planes);
  if (end_peak && options.reject_end_peaks && t.kind != DepthThreshold::Kind::none)
    why.insert(why.begin(), std::string("peak at the sweep's ") + (argmax == 0 ? "first" : "last") +
                                " plane (end-peak rule: the curve is cut off by the sweep)");
  const double candidate_depth = r.metric ? 1.0 / r.candidate : r.candidate;
  switch (t.kind) {
    case DepthThreshold::Kind::fixed:
      if (!(r.sigma2 <= t.value)) why.insert(why.begin(), fmt("sigma2 %.3f > fixed bound %.3f", r.sigma2, t.value));
      break;
    case DepthThreshold::Kind::variable: {
      const double bound = t.slope * candidate_depth + t.shift;
      if (!(r.sigma2 <= bound))
        why.insert(why.begin(),
                   fmt("sigma2 %.3f > variable bound %.3f at depth %.3f", r.sigma2, bound, candidate_depth));
      break;
    }
    case DepthThreshold::Kind::automatic: {
      const PeakMoments m = curve_moments(r.axis, r.fm, max);
      const double half_span = 0.5 * std::abs(r.axis.back() - r.axis.front());
      if (m.spread_ratio() > kAutoMaxSpreadRatioInside)
        why.insert(why.begin(), fmt("auto: peak spread ratio %.2f > %.2f (not one compact peak)", m.spread_ratio(),
                                    kAutoMaxSpreadRatioInside));
      else if (!DepthThreshold::accepts_peak(max, floor, m, half_span) && m.spread_ratio() > kAutoMaxSpreadRatio)
        why.insert(why.begin(), fmt("auto: peak spread ratio %.2f > %.2f with its centroid %.1f widths from the "
                                    "sweep's end (fewer than kAutoInsideWidths: a bump against the end)",
                                    m.spread_ratio(), kAutoMaxSpreadRatio, m.widths_from_end(half_span)));
      if (max < kAutoMinPeakToFloor * std::max(floor, 0.0))
        why.insert(why.begin(),
                   fmt("auto: peak/floor %.2f < %.1f (no peak above the floor)", max / floor, kAutoMinPeakToFloor));
      break;
    }
    case DepthThreshold::Kind::none: break;
  }
  r.verdict =
      "rejected: " + (why.empty() ? fmt("by the estimator (sigma2 %.3f; ", r.sigma2) + rule + ")" : joined(why));
  return r;
}

std::string probe_summary(const ProbeReport& r) {
  std::ostringstream s;
  s << "probe (" << r.pixel.x << "," << r.pixel.y << ") cell (" << r.cell.x << "," << r.cell.y
    << "): " << depth_method_name(r.method) << ", " << r.verdict;
  return s.str();
}

cv::Mat draw_probe_plot(const ProbeReport& r) {
  cv::Mat image = blank_plot({kProbePlotWidth, kProbePlotHeight});
  // The fit's values too, up to twice the measured maximum: a fit far off the curve (gauss on a one-plane peak)
  // runs off the top rather than flattening the measured curve to the axis.
  std::vector<double> ys = r.fm;
  const double fm_max = *std::max_element(r.fm.begin(), r.fm.end());
  for (double v : r.fit_y) ys.push_back(std::min(v, 2 * fm_max));
  PlotRange x = data_range(r.axis, false, 0.03);
  const PlotRange y = data_range(ys, true, 0.1);
  PlotPanel panel(image, {0, 0, kProbePlotWidth, kProbePlotHeight - 62}, x, y);  // room for the verdict below
  panel.draw_axes(
      probe_summary(r).substr(0, probe_summary(r).find(':')) + ": focus curve (" + depth_method_name(r.method) + ")",
      r.metric ? "focus (diopters = 1 / distance in m)" : "plane index", "focus measure");
  const cv::Scalar measured(180, 100, 30), fitted(20, 130, 240), ok(40, 150, 40), bad(30, 30, 210);
  Series curve{"focus measure", r.axis, r.fm, measured, Marker::circle};
  std::vector<Series> legend{curve};
  if (!r.fit_x.empty()) {
    Series fit{r.fit_name, r.fit_x, r.fit_y, fitted, Marker::none};
    panel.draw(fit);
    legend.push_back(fit);
  }
  panel.draw(curve);
  // The chosen depth (or the rejected candidate) on the axis: diopters are 1/depth.
  const double at = std::isfinite(r.depth) ? (r.metric ? 1.0 / r.depth : r.depth) : r.candidate;
  const std::string where =
      r.accepted ? "depth " + depth_text(r.depth, r.metric)
                 : "rejected (peak " + depth_text(r.metric ? 1.0 / r.candidate : r.candidate, r.metric) + ")";
  if (r.method == DepthMethod::heisenberg && std::isfinite(r.candidate) && r.accepted)
    panel.vertical_line(r.candidate, fitted, true, "");  // the refined peak: centroid or Gaussian vertex
  if (r.method == DepthMethod::heisenberg)  // its line is dashed: orange under the accepted depth, the rejected red
    legend.push_back(
        {"refined peak (centroid or Gaussian vertex)", {}, {}, r.accepted ? fitted : bad, Marker::none, true, true});
  if (std::isinf(r.depth))
    panel.vertical_line(*std::min_element(r.axis.begin(), r.axis.end()), ok, false, where);  // the far plane
  else
    panel.vertical_line(at, r.accepted ? ok : bad, !r.accepted, where);
  panel.legend(legend);
  // The verdict under the plot, wrapped at its "; " between rules.
  std::vector<std::string> lines{""};
  for (std::size_t from = 0; from < r.verdict.size();) {
    const std::size_t end = std::min(r.verdict.find("; ", from), r.verdict.size());
    const std::string part = r.verdict.substr(from, end - from) + (end < r.verdict.size() ? ";" : "");
    int baseline = 0;
    if (!lines.back().empty() &&
        cv::getTextSize(lines.back() + " " + part, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width >
            kProbePlotWidth - 20)
      lines.emplace_back();
    lines.back() += (lines.back().empty() ? "" : " ") + part;
    from = end + 2;
  }
  for (std::size_t i = 0; i < lines.size() && i < 3; ++i)
    cv::putText(image, lines[i], {10, kProbePlotHeight - 48 + 17 * static_cast<int>(i)}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                r.accepted ? ok : bad, 1, cv::LINE_AA);
  return image;
}

}  // namespace focusdepth
