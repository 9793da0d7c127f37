#pragma once
// Per-pixel least-squares fit of the focus-curve model (focus_curve_model.hpp) to one sweep's focus values
// (thesis §3.3.4), with ceres::TinySolver (Levenberg–Marquardt, analytic Jacobian): a full ceres::Problem per pixel
// costs ~15–25 µs, far too slow for a map (docs/platform-notes.md); TinySolver is header-only, allocation-free.
//
// Bounds (TinySolver has none): u = 1/o is the logistic map u = u_lo + (u_hi − u_lo)·sigmoid(z) of a free z, with
// [u_lo, u_hi] the sweep's diopter range, so the fit can never leave the sweep; w likewise between min_width_px and
// max_width_px. a and b are free; a fit with a <= 0 (a dip, not a peak) is rejected.
//
// The focus values are divided by the curve's maximum before the fit (the model is linear in a, b, so this changes
// nothing but the conditioning and the meaning of TinySolver's absolute tolerances).
//
// Confidence (thesis: "the error of the fit itself as a criteria for the noise"): two figures at the optimum —
//   explained = 1 − SSR/SST, the share of the curve's variance the model accounts for (noise curves explain little);
//   stderr_dpt = sqrt(SSR/(N−4) · [(JᵀJ)⁻¹]_uu), the standard error of u from the curvature of the cost (Gauss-Newton
//   covariance in the parameters u, w, a, b);
//   snr = a·max_k g(x_k) / sqrt(SSR/(N−4)), the peak's height AS SAMPLED over the residual noise (a·alone would
//   credit a tall peak placed between two planes, of which the samples see only a flank).
// With few planes the focus response (~1 px of blur wide, i.e. a fraction of a plane gap) is often one sample high
// above a noise floor, and a narrow peak fits any single noise spike as well as a surface: explained variance cannot
// tell them apart, the peak's height over the noise can (a noise curve's maximum stands ~2–3 residuals high).
// A fit is accepted when a > 0, u is not pinned at the sweep's ends (a surface beyond the sweep, or a truncated
// curve), explained >= min_explained, snr >= min_snr and stderr_dpt <= max_stderr_dof depth-of-field units (1 dof =
// 1/s dpt, the defocus that blurs by 1 px). confidence = explained·(1 − min_snr/snr) / (1 + (stderr_dpt·s)²), in
// [0, 1], 0 when rejected.
#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "depth/model/focus_curve_model.hpp"
#include "depth/model/focus_curve_profile.hpp"

namespace focusdepth {

class YamlSection;

// How a fit with a known width (FocusCurveFitOptions::fixed_width_px, or the shared width of ModelFitAccumulator's
// second pass) is solved:
//   projected  variable projection (focus_curve_profile.hpp): a and b in closed form, a global grid search over u in
//              the bracket of the sampled peak, then Gauss–Newton steps in u, all on a tabulated kernel. It uses no
//              Ceres: TinySolver fits the free-width first pass that gives the shared width.
//   full       TinySolver over (u, w, a, b) from the refined argmax, a second start when poor (the original path;
//              kept as the reference the projected path is tested and benchmarked against).
// Fits whose width is free always use full.
enum class FocusCurveSolver { projected, full };

struct FocusCurveFitOptions {
  // lognormal by default: on the simulated sweeps it leaves less residual than normal (three objects, 10 frames:
  // mean explained 0.994 vs 0.989; checkerboard calibration: rms 0.0019 vs 0.0149) and snaps less to the planes.
  FocusCurveKernel kernel = FocusCurveKernel::lognormal;
  double min_width_px = 0.3, max_width_px = 30.0;
  int max_iterations = 20;
  double min_explained = 0.5;
  double min_snr = 10.0;
  double max_stderr_dof = 1.5;
  // > 0: w is not fitted but fixed to this (ModelFitAccumulator's second pass, see shared_width).
  double fixed_width_px = 0;
  // ModelFitAccumulator: after the per-cell fits, refit every cell with w fixed to the median w of the accepted
  // cells. With few planes u and w trade off against each other (a peak near a plane with a wide kernel, or between
  // planes with a narrow one, explain the same two or three high samples); w is a property of the optics and the
  // focus measure, nearly the same over the image, so sharing it removes that freedom.
  bool shared_width = true;
  // ModelFitAccumulator with shared_width: when the sweep is too sparse to measure w, the shared width is at most the
  // optics' blur floor (OpticsParams::blur_floor_px: the blur left in focus, w's meaning in focus_curve_model.hpp).
  // A free-width fit measures w only when at least three samples stand on the bump (FocusCurveFit::bump_samples: u,
  // w and a need three); with one or two, any narrower kernel fits as well, and the fit stops at the widest kernel
  // whose flanks the neighbouring samples still tolerate. So when fewer than half of the accepted free fits have
  // three such samples, their median is an upper bound, not a measurement, and the smaller of it and the floor is
  // used. Measured on the three-object scene (natural textures, lognormal, VWC window 24): the response of a dense
  // sweep is 0.6-0.8 px wide; the free-width median is 0.75 px from 40 depth-of-field-stepped planes (72 % of the
  // fits measure w), 0.97 from 20 (14 %), 2.38 from 10 (5 %; the 4 m object then came out 12 % near); floor 0.8.
  bool cap_unmeasured_width = true;
  // ModelFitAccumulator: do not fit cells whose sampled maximum is the first or last plane. Their curve is cut off
  // by the sweep, so the surface may lie beyond it (a wall past the far plane), or the cell mixes a near object's
  // edge with such a wall — the rule of Heisenberg's end peaks (sweep_depth), applied before the fit.
  bool reject_end_peaks = true;
  FocusCurveSolver solver = FocusCurveSolver::projected;
  // Reject, without a fit, curves whose peak stands less than min_snr / 2 robust noise units (1.4826·MAD) above
  // their median — on a sweep whose planes are not sparse (a median plane gap below kSparseSweepGapPx,
  // sweep_focus_level.hpp). The shortcut assumes most samples of a curve are its floor; on a sparse sweep the focus
  // measure starts at wavelet level 3, whose response spans ~4x the blur, so a surface's curve has half its samples
  // on its flanks, the MAD measures the bump, not the noise, and good curves fall below the bound (measured, three
  // objects on optics B, 10 frames, pillbox, calibrated: the 2 m object's centre read snr 5.8 by the pre-screen;
  // 19 % of it kept, 39 % without the pre-screen, at 0.34 / 0.37 % error). There every candidate is fitted and the
  // fit's own tests decide.
  bool prescreen = true;
  // A measured focus response (`focusdepth calibrate`'s focus_response:, depth --calibration): when set, it is the
  // kernel instead of `kernel` (its shape), stretched to the width w (focus_curve_model.hpp). With shared_width the
  // width is still the map's shared one: a response's width depends on the texture's frequencies, which a
  // checkerboard target does not share with a scene (measured, pillbox, optics B, 40 frames: board at 6 m 5.1 %
  // error with w fixed to the target's half width, 1.6 % shared; three objects at 4 m 3.0 % / 2.1 %); without, w is
  // the response's own half width (with_known_width). cap_unmeasured_width does not apply to it.
  std::shared_ptr<const FocusResponseTable> response;
  // projected: table nodes per kernel width w/s (focus_curve_profile.hpp). At 12 the tabulated kernel is within
  // ~1e-5 of the model's (tested); the search visits every 4th node.
  int nodes_per_width = 12;
  // projected with shared_width: the free-width first pass, which only has to give the median width, fits an even
  // sample of at most this many of the candidate cells instead of all of them (0 = all). Its fits are the costly
  // ones (log and exp per residual, ~25 µs a cell on a real scene): at 1024 they were most of a 30-plane map's
  // finish (bench_depth_fit BM_DepthFitSceneLastPlane); a median of 256 is as good (focusdepth eval --method model:
  // the board's and the objects' errors move by less than a seed change moves them).
  int width_sample_cells = 256;
  // Threads a map's fit (fit_map) runs on, the caller's included; at most OpenCV's thread count (cv::getNumThreads,
  // so a caller that runs many sweeps in parallel with cv::setNumThreads(1) gets one). Each cell is fitted alone,
  // so the map does not depend on it. 2: both cores of the target (bench_model_fit, BM_ModelMap320x240).
  int threads = 2;
  // false: the reference path of the map fit, which the fast paths give bit for bit (tested): the pre-screen's
  // exact median and MAD for every curve, one curve at a time. Not in the `model:` block.
  bool fast_paths = true;
  // The `model:` block: kernel, min_width_px, max_width_px, max_iterations, min_explained, min_snr,
  // max_stderr_dof, shared_width, cap_unmeasured_width, reject_end_peaks, solver (projected|full), prescreen,
  // nodes_per_width,
  // width_sample_cells, threads (all optional, range-checked). Calls section.finish().
  static FocusCurveFitOptions from_yaml(YamlSection& section);
};

// The options FocusCurveFitter and ModelFitAccumulator run with: with a response, no fixed width and no shared
// width, fixed_width_px is the response's half width; with a response, cap_unmeasured_width is off.
FocusCurveFitOptions with_known_width(FocusCurveFitOptions options);

struct FocusCurveFit {
  FocusCurveParams params;
  double explained = 0;
  double stderr_dpt = 0;
  double snr = 0;
  // Samples on the fitted bump: a·g(x_k) at least kBumpNoiseRatio times the residual noise sqrt(SSR/(N−4)).
  int bump_samples = 0;
  static constexpr double kBumpNoiseRatio = 3.0;
  double rms_residual = 0;  // sqrt(SSR/N) of the curve divided by its maximum
  double confidence = 0;
  int iterations = 0;
  bool at_bound = false;
  bool accepted = false;
};

// The fits of a whole map; every image CV_32F of the focus-measure grid (NaN where not fitted) except accepted and
// bump_samples (CV_8U, 0 where not fitted).
struct FocusCurveFitMap {
  cv::Mat inverse_distance_dpt, width_px, explained, stderr_dpt, confidence;
  cv::Mat accepted, bump_samples;
};

class FocusCurveFitter {
 public:
  static constexpr int kParameters = 4;  // u, w, a, b

  // plane_distances_m: the focus distance of each plane in plane order (strictly monotonic, > 0), at least
  // kParameters + 1 of them (one residual degree of freedom for the confidence). Throws InputError otherwise.
  FocusCurveFitter(const TwoLensOptics& optics, std::vector<double> plane_distances_m, FocusCurveFitOptions options);
  FocusCurveFitter(BlurProfile blur, std::vector<double> plane_distances_m, FocusCurveFitOptions options);

  const FocusCurveModel& model() const { return model_; }
  const FocusCurveFitOptions& options() const { return options_; }
  std::size_t num_planes() const { return plane_dpt_.size(); }
  const std::vector<double>& plane_dpt() const { return plane_dpt_; }

  // One curve (num_planes() values, plane order), started at initial_dpt (e.g. a refined argmax). A curve with no
  // positive value is returned rejected without a fit.
  FocusCurveFit fit(std::span<const double> fm, double initial_dpt) const;
  // The same, started at the Gaussian vertex through the sampled maximum and its neighbours (gaussian_peak.hpp).
  FocusCurveFit fit(std::span<const double> fm) const;
  double initial_inverse_distance(std::span<const double> fm) const;

  // Every cell of `fm` (one CV_32F map per plane, same size) where initial_dpt (CV_32F, that size) is finite;
  // parallel over rows on options().threads threads (parallel_rows.hpp).
  FocusCurveFitMap fit_map(const std::vector<cv::Mat>& fm, const cv::Mat& initial_dpt) const;

 private:
  struct Workspace;
  // exact_prescreen_snr: a curve the pre-screen rejects reports its robust peak-over-noise as snr (fit()); without,
  // (fit_map, which does not keep snr) most noise curves are rejected by prescreen_rejects_surely, no sort.
  FocusCurveFit fit_with(Workspace& ws, const double* fm, double initial_dpt, bool exact_prescreen_snr = true) const;
  // fit_with's first part: fm normalised into ws.y; the fit when the pre-screen (or a bad curve) rejects it without
  // one, else nothing and the curve's peak, mean and floor (of ws.y) in prepared.
  struct Prepared {
    double peak = 0, mean = 0, floor = 0;
  };
  std::optional<FocusCurveFit> prescreen(Workspace& ws, const double* fm, double initial_dpt, bool exact_prescreen_snr,
                                         Prepared& prepared) const;
  // True only if the pre-screen (peak over the median below half min_snr robust noise units) surely rejects the
  // normalised curve y (its mean given), from three counts instead of the median and MAD; false: undecided.
  bool prescreen_rejects_surely(const double* y, double mean) const;
  // True only if the pre-screen surely passes the normalised curve y (its minimum given), from one count instead of
  // the sort the median and MAD take (most curves that reach a fit); false: undecided.
  bool prescreen_passes_surely(const double* y, double floor) const;
  // One LM run on the normalised curve in ws.y (peak, mean, floor of it known) from initial_dpt.
  // gain_offset: the start's a and b (normalised), else 1 − floor and floor.
  FocusCurveFit solve_from(Workspace& ws, double peak, double mean, double floor, double initial_dpt,
                           std::optional<std::array<double, 2>> gain_offset = std::nullopt) const;
  // The projected solve for the known width (profile_), on the normalised curve in ws.y.
  FocusCurveFit solve_projected(Workspace& ws, double peak, double mean) const;
  // solve_projected on two curves at once (FocusCurveProfile::minimise_pair), each with the fit it gets alone.
  std::array<FocusCurveFit, 2> solve_projected_pair(std::array<Workspace, 2>& ws,
                                                    const std::array<Prepared, 2>& prepared) const;
  // solve_projected's parts: the kernel buffers sized and the index of ws.y's highest sample; the fit at m.
  std::size_t prepare_projected(Workspace& ws) const;
  FocusCurveFit projected_fit(const Workspace& ws, double peak, double mean, const FocusCurveProfile::Minimum& m) const;
  // Residuals, explained variance, snr, the standard error of u and acceptance at (u, w, a, b) on ws.y (normalised,
  // a and b in its units), with the kernel there in ws.g, ws.dg_du, ws.dg_dw; the fields of the fit but iterations.
  // The parameters are returned scaled back by peak. schur_uu: 1/[(JᵀJ)⁻¹]_uu when known (the projected path), else
  // JᵀJ over (u, w, a, b) is inverted.
  FocusCurveFit assess(const Workspace& ws, double peak, double mean, double u, double w, double a, double b,
                       std::optional<double> schur_uu = std::nullopt) const;
  std::size_t nearest_plane(double dpt) const;
  // The full solver's start with the width known: the best u of a grid over the bracket of ws.y's highest sample,
  // and a, b there (closed form).
  std::array<double, 3> bracket_grid_start(const Workspace& ws) const;

  FocusCurveModel model_;
  FocusCurveFitOptions options_;
  std::vector<double> plane_dpt_;
  double u_lo_, u_hi_;
  std::optional<FocusCurveProfile> profile_;  // when the width is fixed and the solver is projected
  bool prescreen_ = true;                     // options_.prescreen on a sweep that is not sparse
};

}  // namespace focusdepth
