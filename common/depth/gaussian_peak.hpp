#pragma once
// Sub-frame peak of a focus curve: a Gaussian through three samples is a parabola through (x, ln y), and its vertex
// is the peak. The abscissae may be unevenly spaced (diopters of a non-uniform sweep), so this is the vertex of the
// general three-point parabola, not the evenly spaced shortcut.
#include <algorithm>
#include <cmath>
#include <optional>

namespace focusdepth {

// The vertex from log-ratios l0 = ln(y0/y1), l2 = ln(y2/y1) (both <= 0 when y1 is the sampled maximum), with x1
// strictly between x0 and x2 (either direction). Returns the vertex clamped to [min(x0,x2), max(x0,x2)], or nullopt
// when x1 is not between its neighbours or the three log-values are not concave (flat: no peak to refine).
inline std::optional<double> gaussian_vertex(double x0, double l0, double x1, double x2, double l2) {
  const double a = x0 - x1, b = x2 - x1;  // abscissae relative to the centre sample
  if (!(a * b < 0)) return std::nullopt;
  // Parabola through (0,0), (a,l0), (b,l2): l = p x + q x² with p = (b² l0 − a² l2) / det, q = (a l2 − b l0) / det,
  // det = a b (b − a). Its vertex −p / (2q) needs no det, and q < 0 (concave) is a sign test: one division in all.
  const double det = a * b * (b - a);
  const double q_det = a * l2 - b * l0;
  if (!(q_det * det < 0)) return std::nullopt;
  const double vertex = x1 - (b * b * l0 - a * a * l2) / (2 * q_det);
  return std::clamp(vertex, std::min(x0, x2), std::max(x0, x2));
}

// (x0, y0), (x1, y1), (x2, y2) with y1 the sampled maximum (y1 >= y0, y1 >= y2). As gaussian_vertex, and nullopt
// when a y is not positive and finite.
inline std::optional<double> gaussian_peak(double x0, double y0, double x1, double y1, double x2, double y2) {
  if (!(y0 > 0) || !(y1 > 0) || !(y2 > 0) || !std::isfinite(y0) || !std::isfinite(y1) || !std::isfinite(y2)) {
    return std::nullopt;
  }
  return gaussian_vertex(x0, std::log(y0 / y1), x1, x2, std::log(y2 / y1));
}

}  // namespace focusdepth
