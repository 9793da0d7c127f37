#include "depth/model/focus_curve_fitter.hpp"

#include <ceres/tiny_solver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <opencv2/core/utility.hpp>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"
#include "depth/gaussian_peak.hpp"
#include "depth/parallel_rows.hpp"
#include "depth/plane_distances.hpp"
#include "depth/sweep_focus_level.hpp"

namespace focusdepth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A cell fit_map does not fit: NaN but its confidence (0) and flags.
const FocusCurveFit kNotFitted = [] {
  FocusCurveFit f;
  f.params.inverse_distance_dpt = f.params.width_px = f.explained = f.stderr_dpt = kNaN;
  return f;
}();
// A logistic position this close to 0 or 1 means the fit ran into the sweep's end.
constexpr double kBoundMargin = 0.005;

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }
// The z whose sigmoid is t, t kept off 0 and 1 so that a start at a bound can still move.
double logit(double t) {
  t = std::clamp(t, 1e-3, 1.0 - 1e-3);
  return std::log(t / (1.0 - t));
}

// The residuals a·g(x_k; u, w) + b − y_k and their Jacobian in the solver's coordinates (z_u, z_w, a, b).
struct CurveCost {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = FocusCurveFitter::kParameters };

  const FocusCurveModel* model;
  const double* x;  // plane diopters
  const double* y;  // normalised focus values
  int n;
  double u_lo, u_span, w_lo, w_span;
  double fixed_w;  // > 0: w is this, its parameter inert

  int NumResiduals() const { return n; }

  bool operator()(const double* p, double* r, double* jacobian) const {
    const double su = sigmoid(p[0]), sw = sigmoid(p[1]);
    const double u = u_lo + u_span * su, w = fixed_w > 0 ? fixed_w : w_lo + w_span * sw;
    const double du_dz = u_span * su * (1.0 - su), dw_dz = fixed_w > 0 ? 0.0 : w_span * sw * (1.0 - sw);
    const double a = p[2], b = p[3];
    if (!jacobian) {  // a trial step: the residuals alone
      for (int k = 0; k < n; ++k) r[k] = a * model->value(x[k], u, w) + b - y[k];
      return true;
    }
    for (int k = 0; k < n; ++k) {
      const auto g = model->kernel(x[k], u, w);
      r[k] = a * g.g + b - y[k];
      jacobian[k] = a * g.dg_du * du_dz;  // column-major, n × 4
      jacobian[n + k] = a * g.dg_dw * dw_dz;
      jacobian[2 * n + k] = g.g;
      jacobian[3 * n + k] = 1.0;
    }
    return true;
  }
};

// Two doubles side by side and the lane masks of their compares (GCC/Clang vector extension, SSE2 on the baseline
// x86-64): the pre-screen's counts without a branch per sample.
using Lanes = double __attribute__((vector_size(16)));
using Counts = long long __attribute__((vector_size(16)));
Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The median of v and the median absolute deviation from it, with "median" the element of rank n/2 (0-based) as
// std::nth_element at begin + n/2 gives it. v is sorted in place; one sort and a merge, no second selection: the
// deviations left of the median rank ascend leftward, those right of it ascend rightward.
std::pair<double, double> median_and_mad(std::vector<double>& v, bool sorted = false) {
  if (!sorted) std::sort(v.begin(), v.end());
  const std::size_t n = v.size(), m = n / 2;
  const double median = v[m];
  std::size_t left = m, right = m;  // next candidates: v[left − 1] and v[right]
  double dev = 0;
  for (std::size_t taken = 0; taken <= m; ++taken) {
    const double dl = left > 0 ? median - v[left - 1] : std::numeric_limits<double>::infinity();
    const double dr = right < n ? v[right] - median : std::numeric_limits<double>::infinity();
    if (dr <= dl) {
      dev = dr;
      ++right;
    } else {
      dev = dl;
      --left;
    }
  }
  return {median, dev};
}

// y sorted into `sorted` by counting each value's rank (ties in index order), without a branch: for a few-frame
// curve faster than std::sort, whose insertion sort mispredicts. The same sorted values. False (nothing done) for
// more than kRankedPlanes values (the n² compares would cost more than the sort) or a NaN: std::sort as before.
constexpr std::size_t kRankedPlanes = 16;
bool sort_by_rank(const std::vector<double>& y, std::vector<double>& sorted) {
  const std::size_t n = y.size();
  if (n > kRankedPlanes) return false;
  for (double v : y)
    if (std::isnan(v)) return false;
  sorted.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rank = 0;
    for (std::size_t j = 0; j < n; ++j) rank += (y[j] < y[i]) | ((y[j] == y[i]) & (j < i));
    sorted[rank] = y[i];
  }
  return true;
}

[[noreturn]] void fail(const std::string& why) { throw InputError("focus-curve fit: " + why); }

}  // namespace

struct FocusCurveFitter::Workspace {
  ceres::TinySolver<CurveCost> solver;
  std::vector<double> y, sorted;
  std::vector<double> g, dg_du, dg_dw;  // the kernel at the optimum, for assess()
  std::vector<double> pair_scratch;     // FocusCurveProfile::minimise_pair's
};

FocusCurveFitOptions FocusCurveFitOptions::from_yaml(YamlSection& section) {
  FocusCurveFitOptions o;
  o.kernel = parse_focus_curve_kernel(section.choice("kernel", {"normal", "lognormal"},
                                                     focus_curve_kernel_name(o.kernel)));
  o.min_width_px = section.get<double>("min_width_px", o.min_width_px, {1e-3, 100.0});
  o.max_width_px = section.get<double>("max_width_px", o.max_width_px, {1e-3, 1000.0});
  if (!(o.max_width_px > o.min_width_px)) section.fail("max_width_px", "must exceed min_width_px");
  o.max_iterations = section.get<int>("max_iterations", o.max_iterations, {1, 1000});
  o.min_explained = section.get<double>("min_explained", o.min_explained, {0.0, 1.0});
  o.min_snr = section.get<double>("min_snr", o.min_snr, {0.0, 1e6});
  o.shared_width = section.get<bool>("shared_width", o.shared_width);
  o.cap_unmeasured_width = section.get<bool>("cap_unmeasured_width", o.cap_unmeasured_width);
  o.reject_end_peaks = section.get<bool>("reject_end_peaks", o.reject_end_peaks);
  o.max_stderr_dof = section.get<double>("max_stderr_dof", o.max_stderr_dof, {0.0, 1e6});
  o.solver = section.choice("solver", {"projected", "full"}, "projected") == "full" ? FocusCurveSolver::full
                                                                                   : FocusCurveSolver::projected;
  o.nodes_per_width = section.get<int>("nodes_per_width", o.nodes_per_width,
                                       {static_cast<int>(FocusCurveProfile::kSearchStride), 1000});
  o.width_sample_cells = section.get<int>("width_sample_cells", o.width_sample_cells, {0, 100000000});
  o.threads = section.get<int>("threads", o.threads, {1, 64});
  o.prescreen = section.get<bool>("prescreen", o.prescreen);
  section.finish();
  return o;
}

FocusCurveFitter::FocusCurveFitter(const TwoLensOptics& optics, std::vector<double> plane_distances_m,
                                   FocusCurveFitOptions options)
    : FocusCurveFitter(BlurProfile::from_optics(optics), std::move(plane_distances_m), options) {}

FocusCurveFitOptions with_known_width(FocusCurveFitOptions options) {
  if (!options.response) return options;
  if (!(options.fixed_width_px > 0) && !options.shared_width)
    options.fixed_width_px = options.response->half_width_px();
  options.cap_unmeasured_width = false;  // the blur floor is no bound on a measured response's width
  return options;
}

FocusCurveFitter::FocusCurveFitter(BlurProfile blur, std::vector<double> plane_distances_m,
                                   FocusCurveFitOptions options)
    : model_(options.response ? FocusCurveModel(blur, options.response) : FocusCurveModel(blur, options.kernel)),
      options_(with_known_width(std::move(options))) {
  if (plane_distances_m.empty()) fail("the sweep has no focus distances (a model fit needs them)");
  if (plane_distances_m.size() < static_cast<std::size_t>(kParameters + 1)) {
    fail(std::to_string(plane_distances_m.size()) + " planes, but the model has " + std::to_string(kParameters) +
         " parameters and needs at least " + std::to_string(kParameters + 1) + " planes");
  }
  if (!(options_.max_width_px > options_.min_width_px) || !(options_.min_width_px > 0)) {
    fail("width bounds must satisfy 0 < min_width_px < max_width_px");
  }
  const int planes = static_cast<int>(plane_distances_m.size());
  if (auto why = check_plane_distances(plane_distances_m, planes)) fail(*why);
  for (double d : plane_distances_m) plane_dpt_.push_back(1.0 / d);
  const auto [lo, hi] = std::minmax_element(plane_dpt_.begin(), plane_dpt_.end());
  u_lo_ = *lo;
  u_hi_ = *hi;
  if (options_.nodes_per_width < static_cast<int>(FocusCurveProfile::kSearchStride)) {
    fail("nodes_per_width must be at least " + std::to_string(FocusCurveProfile::kSearchStride));
  }
  prescreen_ = options_.prescreen && median_plane_gap_px(model_.blur(), plane_distances_m) < kSparseSweepGapPx;
  if (options_.fixed_width_px > 0 && options_.solver == FocusCurveSolver::projected) {
    profile_.emplace(model_, plane_dpt_, options_.fixed_width_px, options_.nodes_per_width);
  }
}

double FocusCurveFitter::initial_inverse_distance(std::span<const double> fm) const {
  const std::size_t k = static_cast<std::size_t>(std::max_element(fm.begin(), fm.end()) - fm.begin());
  if (k == 0 || k + 1 == fm.size()) return plane_dpt_[k];
  const auto v = gaussian_peak(plane_dpt_[k - 1], fm[k - 1], plane_dpt_[k], fm[k], plane_dpt_[k + 1], fm[k + 1]);
  return v.value_or(plane_dpt_[k]);
}

FocusCurveFit FocusCurveFitter::fit(std::span<const double> fm) const { return fit(fm, initial_inverse_distance(fm)); }

FocusCurveFit FocusCurveFitter::fit(std::span<const double> fm, double initial_dpt) const {
  if (fm.size() != plane_dpt_.size()) {
    fail(std::to_string(fm.size()) + " focus values for " + std::to_string(plane_dpt_.size()) + " planes");
  }
  Workspace ws;
  return fit_with(ws, fm.data(), initial_dpt);
}

// The pre-screen's median M (rank m = n/2) and MAD D are bracketed by counts: #{y < t1} <= m gives M >= t1,
// #{y <= t2} > m gives M <= t2; then every y within d of M lies in (t1 − d, t2 + d), so when at most m do, D >= d.
// With d = (1 − t1)/c (c = 1.4826·min_snr/2, and a margin far above rounding) that is c·D > 1 − t1 >= 1 − M: the
// exact test would reject. t1, t2 straddle the mean: for a noise curve the median is near it and the MAD a quarter
// of the range, far more than the (1 − M)/7.4 a rejection needs, so the bracket can be loose.
bool FocusCurveFitter::prescreen_rejects_surely(const double* y, double mean) const {
  const double c = 0.5 * options_.min_snr * 1.4826;
  const std::size_t n = plane_dpt_.size(), m = n / 2;
  const double half = 0.1 * (1.0 - mean);
  const double t1 = mean - half, t2 = mean + half;
  if (!(c > 0) || !(half > 0)) return false;
  constexpr double kMargin = 1 + 1e-6;
  const double d = (1.0 - t1) / c * kMargin * kMargin;
  const double lo = t1 - d, hi = t2 + d;
  // Two samples at a time by lane masks (−1 where true): on noise the compares are coin flips, which branches
  // mispredict.
  Counts below_t1{}, up_to_t2{}, near{};
  const Lanes t1v{t1, t1}, t2v{t2, t2}, lov{lo, lo}, hiv{hi, hi};
  std::size_t k = 0;
  for (; k + 2 <= n; k += 2) {
    const Lanes v = load_lanes(y + k);
    below_t1 -= v < t1v;
    up_to_t2 -= v <= t2v;
    near -= (v > lov) & (v < hiv);
  }
  std::size_t below = static_cast<std::size_t>(below_t1[0] + below_t1[1]);
  std::size_t up_to = static_cast<std::size_t>(up_to_t2[0] + up_to_t2[1]);
  std::size_t within = static_cast<std::size_t>(near[0] + near[1]);
  for (; k < n; ++k) {
    below += y[k] < t1 ? 1 : 0;
    up_to += y[k] <= t2 ? 1 : 0;
    within += y[k] > lo && y[k] < hi ? 1 : 0;
  }
  return below <= m && up_to > m && within <= m;
}

// With M >= f, the curve's minimum: when more than m = n/2 samples lie in [f, f + d], M <= f + d and each of them
// is within d of M, so D <= d. With d = (1 − f)/(1 + c) (c as above, with the margin) that is
// 1 − M >= 1 − f − d = c·d >= c·D: the exact test would pass. A surface's curve has most samples on its floor.
bool FocusCurveFitter::prescreen_passes_surely(const double* y, double floor) const {
  const double c = 0.5 * options_.min_snr * 1.4826;
  constexpr double kMargin = 1 + 1e-6;
  const double d = (1.0 - floor) / (1.0 + c * kMargin * kMargin);
  if (!(c >= 0) || !(d > 0)) return false;
  const double top = floor + d;
  const std::size_t n = plane_dpt_.size();
  Counts lanes_near{};
  const Lanes topv{top, top};
  std::size_t k = 0;
  for (; k + 2 <= n; k += 2) lanes_near -= load_lanes(y + k) <= topv;
  std::size_t near = static_cast<std::size_t>(lanes_near[0] + lanes_near[1]);
  for (; k < n; ++k) near += y[k] <= top ? 1 : 0;
  return near > n / 2;
}

std::optional<FocusCurveFit> FocusCurveFitter::prescreen(Workspace& ws, const double* fm, double initial_dpt,
                                                         bool exact_prescreen_snr, Prepared& prepared) const {
  const int n = static_cast<int>(plane_dpt_.size());
  FocusCurveFit out;
  const double peak = *std::max_element(fm, fm + n);
  if (!(peak > 0) || !std::isfinite(peak) || !std::isfinite(initial_dpt)) {
    out.params.inverse_distance_dpt = kNaN;
    return out;
  }
  ws.y.resize(static_cast<std::size_t>(n));
  double mean = 0;
  for (int k = 0; k < n; ++k) mean += (ws.y[k] = fm[k] / peak);
  mean /= n;
  const double floor = *std::min_element(ws.y.begin(), ws.y.end());

  // Pre-screen: the peak's height over the median, in robust noise units (1.4826·MAD). Most samples of a few-frame
  // curve are floor, so for a surface this is close to the fit's snr; a noise curve's maximum stands ~1.5 units
  // high. Curves below half the acceptance snr are rejected without a fit (they are most cells of a road scene).
  // Not on a sparse sweep, where it rejects good curves (FocusCurveFitOptions::prescreen).
  if (prescreen_ && !exact_prescreen_snr && prescreen_rejects_surely(ws.y.data(), mean)) {
    out.params.inverse_distance_dpt = kNaN;
    return out;
  }
  if (prescreen_ && (!options_.fast_paths || !prescreen_passes_surely(ws.y.data(), floor))) {
    const bool ranked = options_.fast_paths && sort_by_rank(ws.y, ws.sorted);
    if (!ranked) ws.sorted.assign(ws.y.begin(), ws.y.end());
    const auto [median, abs_dev] = median_and_mad(ws.sorted, ranked);
    const double mad = 1.4826 * abs_dev;
    if (1.0 - median < 0.5 * options_.min_snr * mad) {
      out.params.inverse_distance_dpt = kNaN;
      out.snr = mad > 0 ? (1.0 - median) / mad : 0.0;
      return out;
    }
  }
  prepared = {peak, mean, floor};
  return std::nullopt;
}

FocusCurveFit FocusCurveFitter::fit_with(Workspace& ws, const double* fm, double initial_dpt,
                                         bool exact_prescreen_snr) const {
  Prepared prepared;
  if (auto rejected = prescreen(ws, fm, initial_dpt, exact_prescreen_snr, prepared)) return *rejected;
  const double peak = prepared.peak, mean = prepared.mean, floor = prepared.floor;
  FocusCurveFit out;
  if (profile_) return solve_projected(ws, peak, mean);
  // With the width known, start at the best of a grid over the sampled peak's bracket (a and b in closed form at
  // each node, as the projected solver searches): a kernel narrow against the plane gap is flat in u at a start on
  // the plane (the argmax's vertex of a one-sample curve), where Levenberg–Marquardt cannot move.
  if (options_.fixed_width_px > 0) {
    const auto [u, a, b] = bracket_grid_start(ws);
    out = solve_from(ws, peak, mean, floor, u, std::array<double, 2>{a, b});
  } else {
    out = solve_from(ws, peak, mean, floor, initial_dpt);
  }
  if (out.accepted || (!out.at_bound && out.explained >= options_.min_explained)) return out;
  // A second start, half-way from the plane nearest the first start toward its higher neighbour: the cost has a
  // second minimum on the other side of a sampled peak (the kernels are nearly even in Δ), and the logistic bound
  // can trap a start near the sweep's end. The better of the two fits is kept.
  const std::size_t k = nearest_plane(initial_dpt);
  const std::size_t lo = k == 0 ? 1 : k - 1, hi = k + 1 == plane_dpt_.size() ? k - 1 : k + 1;
  const std::size_t side = ws.y[lo] >= ws.y[hi] ? lo : hi;
  FocusCurveFit second = solve_from(ws, peak, mean, floor, 0.5 * (plane_dpt_[k] + plane_dpt_[side]));
  second.iterations += out.iterations;
  return second.rms_residual < out.rms_residual ? second : out;
}

std::array<double, 3> FocusCurveFitter::bracket_grid_start(const Workspace& ws) const {
  const std::size_t n = plane_dpt_.size();
  const std::size_t k = static_cast<std::size_t>(std::max_element(ws.y.begin(), ws.y.end()) - ws.y.begin());
  const double lo = plane_dpt_[k == 0 ? 0 : k - 1], hi = plane_dpt_[k + 1 == n ? k : k + 1];
  // Nodes a third of the kernel's width w/s apart, as the projected search's (focus_curve_profile.hpp), at most 256.
  const double spacing = options_.fixed_width_px / (3.0 * model_.blur().scale_px_per_dpt);
  const int kNodes = static_cast<int>(std::clamp(std::ceil(std::abs(hi - lo) / spacing), 2.0, 256.0));
  double y_mean = 0;
  for (double v : ws.y) y_mean += v;
  y_mean /= static_cast<double>(n);
  double best_u = plane_dpt_[k], best_gain = -std::numeric_limits<double>::infinity();
  double best_a = 1.0, best_b = 0.0;
  std::vector<double> g(n);
  for (int j = 1; j < kNodes; ++j) {
    const double u = lo + (hi - lo) * j / kNodes;
    double g_mean = 0;
    for (std::size_t i = 0; i < n; ++i) g_mean += (g[i] = model_.kernel(plane_dpt_[i], u, options_.fixed_width_px).g);
    g_mean /= static_cast<double>(n);
    double cgg = 0, cgy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      cgg += (g[i] - g_mean) * (g[i] - g_mean);
      cgy += (g[i] - g_mean) * (ws.y[i] - y_mean);
    }
    // SSR(u) = Cyy − Cgy²/Cgg (focus_curve_profile.hpp): the largest Cgy²/Cgg with a = Cgy/Cgg > 0 is the best node.
    const double gain = cgg > 0 && cgy > 0 ? cgy * cgy / cgg : -std::numeric_limits<double>::infinity();
    if (gain > best_gain) {
      best_gain = gain;
      best_u = u;
      best_a = cgy / cgg;
      best_b = y_mean - best_a * g_mean;
    }
  }
  return {best_u, best_a, best_b};
}

std::size_t FocusCurveFitter::nearest_plane(double dpt) const {
  return static_cast<std::size_t>(
      std::min_element(plane_dpt_.begin(), plane_dpt_.end(),
                       [&](double a, double b) { return std::abs(a - dpt) < std::abs(b - dpt); }) -
      plane_dpt_.begin());
}

FocusCurveFit FocusCurveFitter::solve_from(Workspace& ws, double peak, double mean, double floor, double initial_dpt,
                                           std::optional<std::array<double, 2>> gain_offset) const {
  const int n = static_cast<int>(plane_dpt_.size());
  const double u_span = u_hi_ - u_lo_, w_span = options_.max_width_px - options_.min_width_px;
  const CurveCost cost{&model_, plane_dpt_.data(), ws.y.data(), n, u_lo_, u_span, options_.min_width_px, w_span,
                       options_.fixed_width_px};
  // Start: the peak at initial_dpt, as wide as the blur one plane gap away (the curve's half width then falls
  // between samples), at least 1 px.
  const std::size_t nearest = nearest_plane(initial_dpt);
  const double gap = std::abs(plane_dpt_[nearest == 0 ? 1 : nearest] - plane_dpt_[nearest == 0 ? 0 : nearest - 1]);
  const double w0 = std::clamp(std::max(1.0, std::sqrt(model_.blur().squared_px(gap))), options_.min_width_px * 1.01,
                               options_.max_width_px * 0.99);
  // Not at the sweep's ends, where the logistic map is flat and the fit could not move: a quarter of the end gap in.
  const double first_gap = 0.25 * std::abs(plane_dpt_[1] - plane_dpt_[0]);
  const double last_gap = 0.25 * std::abs(plane_dpt_[n - 1] - plane_dpt_[n - 2]);
  const bool first_is_lo = plane_dpt_[0] < plane_dpt_[n - 1];
  const double u0 = std::clamp(initial_dpt, u_lo_ + (first_is_lo ? first_gap : last_gap),
                               u_hi_ - (first_is_lo ? last_gap : first_gap));
  Eigen::Vector4d p(logit((u0 - u_lo_) / u_span), logit((w0 - options_.min_width_px) / w_span),
                    gain_offset ? (*gain_offset)[0] : 1.0 - floor, gain_offset ? (*gain_offset)[1] : floor);
  ws.solver.options.max_num_iterations = options_.max_iterations;
  // Absolute tolerances on the normalised curve (peak 1): a cost change of 1e-8 is far below the noise's ~1e-3.
  ws.solver.options.function_tolerance = 1e-8;
  ws.solver.options.parameter_tolerance = 1e-6;
  const auto& summary = ws.solver.Solve(cost, &p);

  const double tu = sigmoid(p[0]);
  const double u = u_lo_ + u_span * tu;
  const double w =
      options_.fixed_width_px > 0 ? options_.fixed_width_px : options_.min_width_px + w_span * sigmoid(p[1]);
  ws.g.resize(static_cast<std::size_t>(n));
  ws.dg_du.resize(static_cast<std::size_t>(n));
  ws.dg_dw.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto g = model_.kernel(plane_dpt_[k], u, w);
    ws.g[k] = g.g;
    ws.dg_du[k] = g.dg_du;
    ws.dg_dw[k] = options_.fixed_width_px > 0 ? 0.0 : g.dg_dw;
  }
  FocusCurveFit out = assess(ws, peak, mean, u, w, p[2], p[3]);
  out.iterations = summary.iterations;
  return out;
}

std::size_t FocusCurveFitter::prepare_projected(Workspace& ws) const {
  const std::size_t n = plane_dpt_.size();
  ws.g.resize(n);
  ws.dg_du.resize(n);
  ws.dg_dw.assign(n, 0.0);
  return static_cast<std::size_t>(std::max_element(ws.y.begin(), ws.y.end()) - ws.y.begin());
}

FocusCurveFit FocusCurveFitter::solve_projected(Workspace& ws, double peak, double mean) const {
  const std::size_t k = prepare_projected(ws);
  const FocusCurveProfile::Minimum m =
      profile_->minimise(ws.y.data(), k, options_.max_iterations, ws.g.data(), ws.dg_du.data());
  return projected_fit(ws, peak, mean, m);
}

std::array<FocusCurveFit, 2> FocusCurveFitter::solve_projected_pair(std::array<Workspace, 2>& ws,
                                                                    const std::array<Prepared, 2>& prepared) const {
  const std::array<std::size_t, 2> k{prepare_projected(ws[0]), prepare_projected(ws[1])};
  ws[0].pair_scratch.resize(10 * plane_dpt_.size());
  const auto m = profile_->minimise_pair({ws[0].y.data(), ws[1].y.data()}, k, options_.max_iterations,
                                         {ws[0].g.data(), ws[1].g.data()}, {ws[0].dg_du.data(), ws[1].dg_du.data()},
                                         ws[0].pair_scratch.data());
  return {projected_fit(ws[0], prepared[0].peak, prepared[0].mean, m[0]),
          projected_fit(ws[1], prepared[1].peak, prepared[1].mean, m[1])};
}

FocusCurveFit FocusCurveFitter::projected_fit(const Workspace& ws, double peak, double mean,
                                              const FocusCurveProfile::Minimum& m) const {
  if (!m.found) {  // no bump anywhere in the bracket: a dip or a flat curve
    FocusCurveFit out;
    out.params.inverse_distance_dpt = kNaN;
    out.params.width_px = profile_->width_px();
    return out;
  }
  FocusCurveFit out =
      assess(ws, peak, mean, m.inverse_distance_dpt, profile_->width_px(), m.gain, m.offset, m.schur_uu);
  out.iterations = m.steps;
  return out;
}

FocusCurveFit FocusCurveFitter::assess(const Workspace& ws, double peak, double mean, double u, double w, double a,
                                       double b, std::optional<double> schur_uu) const {
  const int n = static_cast<int>(plane_dpt_.size());
  FocusCurveFit out;
  out.params.inverse_distance_dpt = u;
  out.params.width_px = w;
  out.params.gain = a * peak;
  out.params.offset = b * peak;
  const double t = (u - u_lo_) / (u_hi_ - u_lo_);
  out.at_bound = t < kBoundMargin || t > 1.0 - kBoundMargin;

  // Residuals, variance explained, and the Gauss–Newton covariance of (u, w, a, b) at the optimum.
  const bool fixed_w = options_.fixed_width_px > 0;
  double ssr = 0, sst = 0;
  double sampled_peak = 0;
  Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
  for (int k = 0; k < n; ++k) {
    sampled_peak = std::max(sampled_peak, ws.g[k]);
    const double r = a * ws.g[k] + b - ws.y[k];
    ssr += r * r;
    sst += (ws.y[k] - mean) * (ws.y[k] - mean);
    if (!schur_uu) {
      const Eigen::Vector4d j(a * ws.dg_du[k], a * ws.dg_dw[k], ws.g[k], 1.0);
      jtj.noalias() += j * j.transpose();
    }
  }
  out.rms_residual = std::sqrt(ssr / n);
  out.explained = sst > 0 ? std::max(0.0, 1.0 - ssr / sst) : 0.0;
  const double noise = std::sqrt(ssr / (n - kParameters));
  out.snr = noise > 0 ? a * sampled_peak / noise : std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) out.bump_samples += a * ws.g[k] >= FocusCurveFit::kBumpNoiseRatio * noise ? 1 : 0;
  // With w fixed its row and column are zero: invert the other three.
  if (fixed_w) jtj(1, 1) = 1.0;
  const double var_u = schur_uu ? (*schur_uu > 0 ? noise * noise / *schur_uu : std::numeric_limits<double>::infinity())
                                : noise * noise * jtj.ldlt().solve(Eigen::Matrix4d::Identity())(0, 0);
  out.stderr_dpt = var_u >= 0 && std::isfinite(var_u) ? std::sqrt(var_u) : std::numeric_limits<double>::infinity();

  const double dof_stderr = out.stderr_dpt * model_.blur().scale_px_per_dpt;
  out.accepted = a > 0 && !out.at_bound && std::isfinite(u) && out.explained >= options_.min_explained &&
                 out.snr >= options_.min_snr && dof_stderr <= options_.max_stderr_dof;
  const double snr_factor = std::isfinite(out.snr) ? 1.0 - options_.min_snr / std::max(out.snr, 1e-300) : 1.0;
  out.confidence =
      out.accepted ? std::clamp(out.explained * snr_factor / (1.0 + dof_stderr * dof_stderr), 0.0, 1.0) : 0.0;
  return out;
}

FocusCurveFitMap FocusCurveFitter::fit_map(const std::vector<cv::Mat>& fm, const cv::Mat& initial_dpt) const {
  if (fm.size() != plane_dpt_.size()) {
    fail(std::to_string(fm.size()) + " focus-measure maps for " + std::to_string(plane_dpt_.size()) + " planes");
  }
  const cv::Size size = initial_dpt.size();
  if (initial_dpt.type() != CV_32FC1) fail("the initial map is not CV_32FC1");
  for (std::size_t k = 0; k < fm.size(); ++k) {
    if (fm[k].type() != CV_32FC1 || fm[k].size() != size) {
      fail("plane " + std::to_string(k + 1) + ": focus-measure map is not CV_32FC1 of the initial map's size");
    }
  }
  FocusCurveFitMap out;
  // Every cell starts as kNotFitted, one pass per image (put() writes the fitted ones): most cells of a scene have
  // no start.
  const std::pair<cv::Mat*, double> not_fitted[] = {{&out.inverse_distance_dpt, kNotFitted.params.inverse_distance_dpt},
                                                    {&out.width_px, kNotFitted.params.width_px},
                                                    {&out.explained, kNotFitted.explained},
                                                    {&out.stderr_dpt, kNotFitted.stderr_dpt},
                                                    {&out.confidence, kNotFitted.confidence}};
  for (const auto& [m, value] : not_fitted) {
    m->create(size, CV_32F);
    m->setTo(cv::Scalar(static_cast<float>(value)));
  }
  out.accepted = cv::Mat::zeros(size, CV_8U);  // kNotFitted: not accepted, no bump samples
  out.bump_samples = cv::Mat::zeros(size, CV_8U);
  const int n = static_cast<int>(fm.size());
  const int threads = std::clamp(std::min(options_.threads, cv::getNumThreads()), 1, 64);
  const auto put = [&out](int y, int x, const FocusCurveFit& f) {
    out.inverse_distance_dpt.ptr<float>(y)[x] = static_cast<float>(f.params.inverse_distance_dpt);
    out.width_px.ptr<float>(y)[x] = static_cast<float>(f.params.width_px);
    out.explained.ptr<float>(y)[x] = static_cast<float>(f.explained);
    out.stderr_dpt.ptr<float>(y)[x] = static_cast<float>(f.stderr_dpt);
    out.confidence.ptr<float>(y)[x] = static_cast<float>(f.confidence);
    out.accepted.ptr<std::uint8_t>(y)[x] = f.accepted ? 1 : 0;
    out.bump_samples.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(std::min(f.bump_samples, 255));
  };
  // The fast path solves the curves that pass the pre-screen two at a time (solve_projected_pair); each cell's fit is
  // the one it gets alone, so which cells pair up (row blocks, threads) does not matter.
  const bool pairs = profile_ && options_.fast_paths;
  parallel_rows(size.height, threads, [&](int first_row, int end_row) {
    std::array<Workspace, 2> ws;
    struct Pending {
      bool waiting = false;  // a curve in ws[0] waits for a second
      int y = 0, x = 0;
      Prepared prepared;
    } pending;
    std::vector<double> curve(static_cast<std::size_t>(n));
    std::vector<const float*> src(static_cast<std::size_t>(n));
    for (int y = first_row; y < end_row; ++y) {
      for (int k = 0; k < n; ++k) src[k] = fm[k].ptr<float>(y);
      const float* init = initial_dpt.ptr<float>(y);
      for (int x = 0; x < size.width; ++x) {
        if (!std::isfinite(init[x])) continue;  // left not fitted
        for (int k = 0; k < n; ++k) curve[k] = src[k][x];
        if (!pairs) {
          put(y, x, fit_with(ws[0], curve.data(), init[x], false));
          continue;
        }
        Prepared prepared;
        if (auto rejected = prescreen(ws[pending.waiting ? 1 : 0], curve.data(), init[x], false, prepared)) {
          put(y, x, *rejected);
        } else if (!pending.waiting) {
          pending = Pending{true, y, x, prepared};
        } else {
          const auto fits = solve_projected_pair(ws, {pending.prepared, prepared});
          put(pending.y, pending.x, fits[0]);
          put(y, x, fits[1]);
          pending.waiting = false;
        }
      }
    }
    if (pending.waiting)
      put(pending.y, pending.x, solve_projected(ws[0], pending.prepared.peak, pending.prepared.mean));
  });
  return out;
}

}  // namespace focusdepth
