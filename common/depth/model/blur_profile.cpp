#include "depth/model/blur_profile.hpp"

namespace focusdepth {

// σ(+h) = s·h/(1 + κh) and σ(−h) = s·h/(1 − κh), so 1/σ(+h) + 1/σ(−h) = 2/(s·h) and
// 1/σ(+h) − 1/σ(−h) = 2κ/s. Δ = 1/i − 1/o = ±h with the plane at 1 m means objects at 1/(1 ∓ h) m.
BlurProfile BlurProfile::from_optics(const TwoLensOptics& optics) {
  constexpr double kPlane_m = 1.0, kH = 0.5;
  const double inv_plus = 1.0 / optics.blur_radius_px(1.0 / (1.0 / kPlane_m - kH), kPlane_m);
  const double inv_minus = 1.0 / optics.blur_radius_px(1.0 / (1.0 / kPlane_m + kH), kPlane_m);
  BlurProfile p;
  p.scale_px_per_dpt = 2.0 / (kH * (inv_plus + inv_minus));
  p.asymmetry_m = p.scale_px_per_dpt * (inv_plus - inv_minus) / 2.0;
  return p;
}

}  // namespace focusdepth
