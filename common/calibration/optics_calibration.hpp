#pragma once
// Calibration of the optics the focus-curve model needs, from target sweeps at known distances: one Ceres problem
// over all selected target cells and frames of all sweeps.
//
// Residual per cell c (sweep j) and frame k, on the cell's curve divided by its maximum:
//     r = a_c · g(q) + b_c − FM_ck / max_k FM_ck,   q = (γ·Δ/(1 + κΔ))²,   Δ = (P_k − β) − 1/o_j
// (eq. 3.11: 1/i = P − β; eq. 3.25 in BlurProfile's form σ = s·Δ/(1 + κΔ)), with per-cell nuisance gain a_c and
// offset b_c, and two global unknowns — the well-conditioned set, and why:
//   β    [dpt]     eq. 3.11's offset between lens power and focal-plane inverse distance: fixed by where each sweep
//                  peaks (P* = β + 1/o), the best-conditioned parameter. With f1 and D1 known (data sheets) it gives
//                  D2 = 1/β + D1·f1/(D1 − f1), and so κ = D2/(D2β − 1), the blur's asymmetry.
//   γ    [1/dpt]   the blur scale in units of the focus response's width, s/w = (R/d)·D1/((D2β − 1)²·w): fixed by
//                  the curves' widths. R/d itself is NOT observable from focus curves: the curves depend on σ/w
//                  only, and w — how wide the focus measure's response is in pixels of blur — depends on the texture
//                  (measured: w ≈ the blur floor for natural textures, ~2x narrower for a checkerboard's step edges).
//                  It is reported with R/d = γ·w·(D2β−1)²/D1 for w = the optics' blur floor, for information only.
// The per-pixel model needs exactly these: κ (from β) and s/w, which its per-pixel width absorbs; so the optics block
// written back changes lens_separation_mm only.
// Loss: Huber on the normalised residual (glints, cells at the board's edge that see the wall). Uncertainty:
// ceres::Covariance of (β, γ), scaled by the residual variance (a lower bound: it assumes the kernel is exact).
#include <string>
#include <vector>

#include "calibration/target_sweep.hpp"
#include "depth/model/focus_curve_model.hpp"
#include "optics/optics_params.hpp"

namespace focusdepth {

struct OpticsCalibrationOptions {
  // lognormal: with normal, γ does not scale with R (measured: +20 % R gave +163 % γ, the kernel's shape error
  // absorbed into the scale); with lognormal +20 % R gives +19 % γ.
  FocusCurveKernel kernel = FocusCurveKernel::lognormal;
  int cells_per_sweep = 48;     // the most textured target cells of each sweep (largest focus-curve maximum)
  double huber_scale = 0.05;    // on the normalised residual
  int max_iterations = 100;
};

struct OpticsCalibration {
  OpticsParams optics;              // the initial parameters with lens_separation_mm fitted
  double beta_dpt = 0, beta_stderr_dpt = 0;
  double blur_scale_per_dpt = 0, blur_scale_stderr_per_dpt = 0;  // γ = s/w
  double lens_separation_stderr_mm = 0;
  double r_over_d_at_floor = 0;     // R/d if the response width were the blur floor (information only)
  std::size_t cells = 0, residuals = 0;
  double rms_residual = 0;              // normalised focus units, over all residuals
  std::vector<double> sweep_rms;        // per sweep
  std::string solver_report;            // ceres::Solver::Summary::BriefReport()
};

// Throws InputError naming the sweep on: fewer than 2 sweeps, a sweep with fewer than 5 frames, powers and maps of
// different counts, maps of different sizes or types, a mask of another size, no textured target cell, a target
// distance that is not positive.
OpticsCalibration calibrate_optics(const std::vector<TargetSweep>& sweeps, const OpticsParams& initial,
                                   const OpticsCalibrationOptions& options = {});

}  // namespace focusdepth
