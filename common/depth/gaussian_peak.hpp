#pragma once
// Sub-frame peak of a focus curve: a Gaussian through three samples is a parabola through (x, ln y), and its vertex
// is the peak. The abscissae may be unevenly spaced (diopters of a non-uniform sweep), so this is the vertex of the
// general three-point parabola, not the evenly spaced shortcut.
#include <algorithm>
#include <cmath>
#include <optional>

namespace focusdepth {

// (x0, y0), (x1, y1), (x2, y2) with y1 the sampled maximum (y1 >= y0, y1 >= y2) and x1 strictly between x0 and x2
// (either direction). Returns the vertex clamped to [min(x0,x2), max(x0,x2)], or nullopt when a y is not positive or
// finite, x1 is not between its neighbours, or the three log-values are collinear (no curvature: no peak to refine).
inline std::optional<double> gaussian_peak(double x0, double y0, double x1, double y1, double x2, double y2) {
  if (!(y0 > 0) || !(y1 > 0) || !(y2 > 0) || !std::isfinite(y0) || !std::isfinite(y1) || !std::isfinite(y2)) {
    return std::nullopt;
  }
  const double a = x0 - x1, b = x2 - x1;  // abscissae relative to the centre sample
  if (!(a * b < 0)) return std::nullopt;
  const double l0 = std::log(y0 / y1), l2 = std::log(y2 / y1);  // <= 0 when y1 is the maximum
  // Parabola through (0,0), (a,l0), (b,l2): l = p x + q x²; vertex at −p / (2q).
  const double det = a * b * (b - a);
  const double q = (a * l2 - b * l0) / det;
  if (!(q < 0)) return std::nullopt;  // not concave: flat or a numerical tie
  const double p = (b * b * l0 - a * a * l2) / det;
  const double vertex = x1 - p / (2 * q);
  return std::clamp(vertex, std::min(x0, x2), std::max(x0, x2));
}

}  // namespace focusdepth
