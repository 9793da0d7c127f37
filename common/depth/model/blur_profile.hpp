#pragma once
// The geometric blur of eq. 3.25 as a function of defocus in diopters, in the closed form the fits need.
//
// With Δ = 1/i − 1/o (eq. 3.23) and A = D1/f1 − 1, the defocus ratio of eq. 3.16 simplifies, because A equals
// D1·β/(D2·β − 1) (eq. 3.11 makes the ratio vanish at Δ = 0), to
//     D1/a − 1 = D1·Δ / ((D2β − 1)·(D2β − 1 + D2·Δ)),
// so eq. 3.25 is a linear-fractional function of Δ:
//     σ(Δ) = s·|Δ| / (1 + κ·Δ),   s = (R/d)·D1/(D2β − 1)²  [px per dpt],   κ = D2/(D2β − 1)  [m].
// s is the blur per diopter at focus (the inverse of the 1 px depth of field); κ makes the blur asymmetric
// (nearer than the plane blurs faster than farther, figs. 3-18..3-19). Both are read off TwoLensOptics itself
// (two samples of blur_radius_px determine a linear-fractional curve exactly), so the optics formula lives in
// one place. The fits use σ², which is smooth through focus.
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

struct BlurProfile {
  double scale_px_per_dpt = 0;  // s
  double asymmetry_m = 0;       // κ

  // s and κ of these optics (exact, from two samples of eq. 3.25 at Δ = ±0.5 dpt around a 1 m plane).
  static BlurProfile from_optics(const TwoLensOptics& optics);
  // s and κ from the eq. 3.25 constants directly: β [dpt], D1, D2 [m], R/d (aperture radius over pixel pitch).
  // Templated so that the calibration can differentiate through it.
  template <typename T>
  static void constants(const T& beta_dpt, double d1_m, const T& d2_m, const T& r_over_d, T* scale, T* asymmetry) {
    const T m = d2_m * beta_dpt - 1.0;  // D2β − 1 (> 0 for a real intermediate image)
    *scale = r_over_d * d1_m / (m * m);
    *asymmetry = d2_m / m;
  }

  // σ² for a defocus Δ (dpt): s²Δ² / (1 + κΔ)². Valid while 1 + κΔ > 0 (Δ > −8 dpt for the defaults).
  double squared_px(double delta_dpt) const {
    const double t = scale_px_per_dpt * delta_dpt / (1.0 + asymmetry_m * delta_dpt);
    return t * t;
  }
  // d σ² / d Δ = 2 s² Δ / (1 + κΔ)³.
  double squared_derivative(double delta_dpt) const {
    const double den = 1.0 + asymmetry_m * delta_dpt;
    return 2.0 * scale_px_per_dpt * scale_px_per_dpt * delta_dpt / (den * den * den);
  }
};

}  // namespace focusdepth
