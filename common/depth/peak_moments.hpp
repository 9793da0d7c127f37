#pragma once
// The focus peak of one cell's curve as a distribution on the sweep's axis (diopters with focus distances, plane
// index without): the moments of q = (FM / max FM)^8 integrated over the axis, each plane weighted by the span of
// the axis it samples (half the gap to each neighbour).
//
// Why the 8th power: it keeps the part of the curve near its maximum (a value at half the maximum weighs 1/256, a
// noise floor at a tenth nothing) without choosing a cut, so the moments describe the peak, not the floor or the
// defocused tails. Why the spacing weights: a 5 cm sweep samples 8 m forty times as densely in diopters as 1 m; on
// a flat-topped curve (a pillbox PSF is flat near focus) an argmax or an unweighted centroid lands anywhere on the
// top, which in metres is biased far. Blur is symmetric in diopters, so the weighted centroid is the focus.
//
// The moments are accumulated relative to the running maximum (rescaled by (old/new max)^8 when it rises), so
// they stay in float range for any focus values and need no second pass.
#include <algorithm>
#include <cmath>

namespace focusdepth {

inline constexpr int kPeakPower = 8;

struct PeakMoments {
  double mass = 0;    // Σ w q⁸: the peak's width on the axis (1 plane's span for a one-plane spike)
  double first = 0;   // Σ w x q⁸, x centred on the axis's middle
  double second = 0;  // Σ w x² q⁸

  double centroid() const { return first / mass; }  // centred abscissa
  double spread() const {
    const double c = centroid();
    return std::sqrt(std::max(0.0, second / mass - c * c));
  }
  // The peak's width in planes of the spacing `plane_weight` at its maximum.
  double planes_wide(double plane_weight) const { return mass / plane_weight; }
  // Spread relative to width: ≈ 0.29 for a flat top, 0.40 for a Gaussian, whatever their width, larger for a
  // curve with two separate peaks or with its mass spread over the sweep (noise).
  double spread_ratio() const { return spread() / mass; }
  // How far the centroid is from the nearer end of the axis, in peak widths (mass): the axis is centred, so its ends
  // are at ±half_span. Small for a peak hugging the sweep's end.
  double widths_from_end(double half_span) const { return (half_span - std::abs(centroid())) / mass; }
};

}  // namespace focusdepth
