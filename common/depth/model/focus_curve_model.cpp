#include "depth/model/focus_curve_model.hpp"

#include <cmath>

#include "config/config_error.hpp"

namespace focusdepth {

FocusCurveKernel parse_focus_curve_kernel(const std::string& name) {
  if (name == "normal") return FocusCurveKernel::normal;
  if (name == "lognormal") return FocusCurveKernel::lognormal;
  throw InputError("focus-curve kernel '" + name + "' is not one of normal, lognormal");
}

std::string focus_curve_kernel_name(FocusCurveKernel kernel) {
  return kernel == FocusCurveKernel::normal ? "normal" : "lognormal";
}

FocusCurveModel::KernelValue FocusCurveModel::kernel(double plane_dpt, double u, double w) const {
  const double delta = plane_dpt - u;  // Δ = 1/i − 1/o
  const double inv_w2 = 1.0 / (w * w);
  const double q = blur_.squared_px(delta) * inv_w2;
  // dq/du = −(dσ²/dΔ)/w² (dΔ/du = −1); dq/dw = −2q/w.
  const double dq_du = -blur_.squared_derivative(delta) * inv_w2;
  const double dq_dw = -2.0 * q / w;
  if (response_) {  // G(q·w_½²): dg/dq = G'·w_½²
    const double half2 = response_->half_width_px() * response_->half_width_px();
    const FocusResponseTable::Value v = response_->at_squared(q * half2);
    const double dg_dq = v.dg_dsigma2 * half2;
    return {v.g, dg_dq * dq_du, dg_dq * dq_dw};
  }
  const double g = kernel_of_q(kernel_, q);
  const double dg_dq = kernel_ == FocusCurveKernel::normal ? -g * g : -g * std::log1p(q) / (1.0 + q);
  return {g, dg_dq * dq_du, dg_dq * dq_dw};
}

}  // namespace focusdepth
