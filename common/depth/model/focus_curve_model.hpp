#pragma once
// The focus curve of one pixel over a sweep (thesis §3.3.3): FM(i) ≈ a·g(σ(i; o), w) + b, where σ is the geometric
// blur of eq. 3.25 for a surface at distance o with the focus at plane i (BlurProfile), and the kernel g smooths the
// kink that |σ| has at focus (fig. 3-19) with a width w in pixels — the blur that is left in focus (diffraction,
// pixel integration, the focus measure's own window), cf. the "compensation for Fourier optics" of §3.3.3.
//
// Both kernels are functions of q = σ²/w², so they are smooth through focus, peak at g = 1 where σ = 0, and a is
// the curve's height above its floor b:
//   normal:    g = 1 / (1 + q)                    = w² / (σ² + w²): the blur in quadrature with a floor w, and
//                                                   FM ∝ 1/σ² far from focus (eq. 3.30).
//   lognormal: g = exp(−½·ln²(1 + q))             : a Gaussian in L = ln(σ_eff²/w²), σ_eff² = σ² + w², i.e. a
//                                                   log-normal bump in the effective blur (figs. 3-20..3-22). Near
//                                                   focus g ≈ 1 − q²/2, flatter than normal's 1 − q (the smoother
//                                                   transition at the maximum of fig. 3-22); far from focus it falls
//                                                   faster than any power of σ.
//   measured:  g = G(σ²·(w_½/w)²)                : a measured response G (FocusResponseTable, `focusdepth calibrate`)
//                                                   of half width w_½, stretched to the width w; at w = w_½ it is the
//                                                   measured response itself, which is how the fit uses it (the width
//                                                   fixed: the table already holds the response's shape and scale).
// Both are asymmetric in distance and in diopters through σ (eq. 3.25's 1 + κΔ), not through the kernel.
// Free parameters per pixel: inverse distance u = 1/o (diopters: blur is nearly symmetric there, so the fit is well
// conditioned), w, a, b. The optics (s, κ) are fixed by calibration.
#include <cmath>
#include <memory>
#include <string>

#include "depth/model/blur_profile.hpp"
#include "depth/model/focus_response_table.hpp"

namespace focusdepth {

enum class FocusCurveKernel { normal, lognormal };
FocusCurveKernel parse_focus_curve_kernel(const std::string& name);  // "normal" | "lognormal"; throws InputError
std::string focus_curve_kernel_name(FocusCurveKernel kernel);

struct FocusCurveParams {
  double inverse_distance_dpt = 0;  // u = 1/o
  double width_px = 1;              // w
  double gain = 1;                  // a
  double offset = 0;                // b
};

class FocusCurveModel {
 public:
  FocusCurveModel(BlurProfile blur, FocusCurveKernel kernel) : blur_(blur), kernel_(kernel) {}
  // The measured kernel: `kernel` is not used.
  FocusCurveModel(BlurProfile blur, std::shared_ptr<const FocusResponseTable> response)
      : blur_(blur), kernel_(FocusCurveKernel::lognormal), response_(std::move(response)) {}

  const BlurProfile& blur() const { return blur_; }
  FocusCurveKernel kernel() const { return kernel_; }
  const FocusResponseTable* response() const { return response_.get(); }

  // g at a plane of inverse distance plane_dpt (1/i), and its partial derivatives in u and w.
  struct KernelValue {
    double g, dg_du, dg_dw;
  };
  KernelValue kernel(double plane_dpt, double inverse_distance_dpt, double width_px) const;
  // kernel(...).g alone, bit for bit (the same arithmetic), without the derivatives' log1p: the solver's trial
  // steps need only the residuals.
  double value(double plane_dpt, double inverse_distance_dpt, double width_px) const;

  // g as a function of q = σ²/w² for the built-in kernels, templated so that the calibration's automatic derivatives go
  // through it.
  template <typename T>
  static T kernel_of_q(FocusCurveKernel kernel, const T& q) {
    using std::exp;
    using std::log;
    if (kernel == FocusCurveKernel::normal) return T(1.0) / (T(1.0) + q);
    const T l = log(T(1.0) + q);
    return exp(T(-0.5) * l * l);
  }

  // a·g + b.
  double evaluate(double plane_dpt, const FocusCurveParams& p) const {
    return p.gain * kernel(plane_dpt, p.inverse_distance_dpt, p.width_px).g + p.offset;
  }

 private:
  BlurProfile blur_;
  FocusCurveKernel kernel_;
  std::shared_ptr<const FocusResponseTable> response_;  // set: the measured kernel
};

// Inline: the fits evaluate them for every plane of every solver step.
inline double FocusCurveModel::value(double plane_dpt, double u, double w) const {
  const double delta = plane_dpt - u;
  const double inv_w2 = 1.0 / (w * w);
  const double q = blur_.squared_px(delta) * inv_w2;
  if (response_) {
    const double half2 = response_->half_width_px() * response_->half_width_px();
    return response_->at_squared(q * half2).g;
  }
  return kernel_of_q(kernel_, q);
}

inline FocusCurveModel::KernelValue FocusCurveModel::kernel(double plane_dpt, double u, double w) const {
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
