#include "calibration/optics_calibration.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibration/target_cells.hpp"
#include "config/config_error.hpp"
#include "depth/model/blur_profile.hpp"

namespace focusdepth {
namespace {

// The fixed optics: f1, D1 (and the pixel pitch, inside R/d) from the data sheets.
struct FixedOptics {
  double d1_m;
  double conjugate_m;  // D1·f1/(D1 − f1): D2 = 1/β + conjugate (eq. 3.11)
};

// One frame of one cell: a·g(q) + b − y, q = (γΔ/(1 + κΔ))², κ from β.
struct CellFrameResidual {
  double power_dpt, inverse_target_dpt, y;
  FocusCurveKernel kernel;
  FixedOptics fixed;

  template <typename T>
  bool operator()(const T* global, const T* cell, T* residual) const {
    const T beta = global[0], gamma = global[1];
    const T d2 = T(1.0) / beta + T(fixed.conjugate_m);
    T s, kappa;
    BlurProfile::constants(beta, fixed.d1_m, d2, T(1.0), &s, &kappa);  // κ only: the scale is γ
    const T delta = (T(power_dpt) - beta) - T(inverse_target_dpt);
    const T t = gamma * delta / (T(1.0) + kappa * delta);
    const T q = t * t;
    residual[0] = cell[0] * FocusCurveModel::kernel_of_q(kernel, q) + cell[1] - T(y);
    return true;
  }
};

struct Cell {
  std::size_t sweep;
  cv::Point at;
  std::vector<double> y;  // normalised curve
  double params[2];       // a, b
};

// A target cell with its nuisance gain and offset (a, b), started at the curve's range.
Cell make_cell(TargetCell t) {
  Cell c{t.sweep, t.at, std::move(t.y), {1.0, 0.0}};
  const double floor = *std::min_element(c.y.begin(), c.y.end());
  c.params[0] = 1.0 - floor;
  c.params[1] = floor;
  return c;
}

// β from where each sweep peaks: the power of the largest mean curve value is ≈ β + 1/o (median over sweeps).
double initial_beta(const std::vector<TargetSweep>& sweeps, const std::vector<Cell>& cells) {
  std::vector<double> estimates;
  for (std::size_t j = 0; j < sweeps.size(); ++j) {
    std::vector<double> mean(sweeps[j].lens_power_dpt.size(), 0.0);
    for (const Cell& c : cells) {
      if (c.sweep != j) continue;
      for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += c.y[k];
    }
    const std::size_t k = static_cast<std::size_t>(std::max_element(mean.begin(), mean.end()) - mean.begin());
    estimates.push_back(sweeps[j].lens_power_dpt[k] - 1.0 / sweeps[j].target_distance_m);
  }
  std::nth_element(estimates.begin(), estimates.begin() + static_cast<std::ptrdiff_t>(estimates.size() / 2),
                   estimates.end());
  return estimates[estimates.size() / 2];
}

}  // namespace

OpticsCalibration calibrate_optics(const std::vector<TargetSweep>& sweeps, const OpticsParams& initial,
                                   const OpticsCalibrationOptions& options) {
  validate_target_sweeps(sweeps);
  const TwoLensOptics start(initial);  // validates the fixed parameters
  const double f1 = initial.focal_length_mm * 1e-3, d1 = initial.sensor_distance_mm * 1e-3;
  const FixedOptics fixed{d1, d1 * f1 / (d1 - f1)};
  const double width_px = initial.blur_floor_px > 0 ? initial.blur_floor_px : 1.0;

  std::vector<Cell> cells;
  for (std::size_t j = 0; j < sweeps.size(); ++j) {
    for (TargetCell& t : select_target_cells(sweeps[j], j, options.cells_per_sweep))
      cells.push_back(make_cell(std::move(t)));
  }
  double global[2] = {initial_beta(sweeps, cells), BlurProfile::from_optics(start).scale_px_per_dpt / width_px};

  ceres::Problem problem;
  std::size_t residuals = 0;
  for (Cell& c : cells) {
    const TargetSweep& s = sweeps[c.sweep];
    for (std::size_t k = 0; k < c.y.size(); ++k) {
      auto* cost = new ceres::AutoDiffCostFunction<CellFrameResidual, 1, 2, 2>(new CellFrameResidual{
          s.lens_power_dpt[k], 1.0 / s.target_distance_m, c.y[k], options.kernel, fixed});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(options.huber_scale), global, c.params);
      ++residuals;
    }
  }
  // β > 0 keeps D2 finite and the intermediate image real; γ > 0.
  problem.SetParameterLowerBound(global, 0, 1e-3);
  problem.SetParameterLowerBound(global, 1, 1.0);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) throw InputError("calibration: the solver failed: " + summary.BriefReport());

  OpticsCalibration out;
  out.solver_report = summary.BriefReport();
  out.cells = cells.size();
  out.residuals = residuals;
  out.beta_dpt = global[0];
  out.blur_scale_per_dpt = global[1];
  out.optics = initial;
  out.optics.lens_separation_mm = (1.0 / out.beta_dpt + fixed.conjugate_m) * 1e3;
  const double m = out.optics.lens_separation_mm * 1e-3 * out.beta_dpt - 1.0;  // D2β − 1
  out.r_over_d_at_floor = out.blur_scale_per_dpt * width_px * m * m / d1;

  // Residuals per sweep (plain, not robustified), with the fitted parameters.
  out.sweep_rms.assign(sweeps.size(), 0.0);
  std::vector<std::size_t> counts(sweeps.size(), 0);
  double total = 0;
  for (const Cell& c : cells) {
    const TargetSweep& s = sweeps[c.sweep];
    for (std::size_t k = 0; k < c.y.size(); ++k) {
      const CellFrameResidual r{s.lens_power_dpt[k], 1.0 / s.target_distance_m, c.y[k], options.kernel, fixed};
      double e = 0;
      r(global, c.params, &e);
      out.sweep_rms[c.sweep] += e * e;
      total += e * e;
      ++counts[c.sweep];
    }
  }
  for (std::size_t j = 0; j < sweeps.size(); ++j) out.sweep_rms[j] = std::sqrt(out.sweep_rms[j] / counts[j]);
  out.rms_residual = std::sqrt(total / static_cast<double>(residuals));

  // Uncertainty of (β, R/d): Ceres's covariance assumes unit residual variance, so scale by the fit's.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{global, global}};
  if (covariance.Compute(blocks, &problem)) {
    double cov[4];
    covariance.GetCovarianceBlock(global, global, cov);
    const double dof = static_cast<double>(residuals) - 2.0 - 2.0 * static_cast<double>(cells.size());
    const double variance = dof > 0 ? 2.0 * summary.final_cost / dof : 0.0;
    out.beta_stderr_dpt = std::sqrt(std::max(0.0, cov[0] * variance));
    out.blur_scale_stderr_per_dpt = std::sqrt(std::max(0.0, cov[3] * variance));
    out.lens_separation_stderr_mm = out.beta_stderr_dpt / (out.beta_dpt * out.beta_dpt) * 1e3;  // |dD2/dβ| = 1/β²
  } else {
    out.beta_stderr_dpt = out.blur_scale_stderr_per_dpt = out.lens_separation_stderr_mm =
        std::numeric_limits<double>::infinity();
  }
  return out;
}

}  // namespace focusdepth
