#include "depth/model/focus_response_table.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

std::string node_text(std::size_t i) { return "node " + std::to_string(i + 1); }

}  // namespace

FocusResponseTable::FocusResponseTable(std::vector<double> sigma_px, std::vector<double> values)
    : sigma_px_(std::move(sigma_px)), values_(std::move(values)) {
  const std::size_t n = sigma_px_.size();
  if (n < 3) throw InputError(std::to_string(n) + " nodes; a focus response needs at least 3");
  if (values_.size() != n) {
    throw InputError(std::to_string(values_.size()) + " response values for " + std::to_string(n) + " blur nodes");
  }
  if (sigma_px_[0] != 0.0) throw InputError("the first blur node is " + std::to_string(sigma_px_[0]) + " px, not 0");
  if (values_[0] != 1.0) throw InputError("the response in focus is " + std::to_string(values_[0]) + ", not 1");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(sigma_px_[i]) || (i > 0 && !(sigma_px_[i] > sigma_px_[i - 1]))) {
      throw InputError(node_text(i) + ": blur " + std::to_string(sigma_px_[i]) + " px does not increase");
    }
    if (!(values_[i] >= 0.0 && values_[i] <= 1.0)) {
      throw InputError(node_text(i) + ": response " + std::to_string(values_[i]) + " is not in [0, 1]");
    }
    if (i > 0 && values_[i] > values_[i - 1]) {
      throw InputError(node_text(i) + ": response " + std::to_string(values_[i]) +
                       " rises above the previous node's (a focus response does not grow with blur)");
    }
  }
  if (!(values_.back() < 0.5)) throw InputError("the response never falls below 1/2: no width to fit with");

  x_.resize(n);
  for (std::size_t i = 0; i < n; ++i) x_[i] = sigma_px_[i] * sigma_px_[i];
  // Fritsch–Carlson: secant slopes, the harmonic-type mean at interior nodes (0 where the secants change sign or
  // one is flat), which keeps the interpolant monotone between monotone data.
  std::vector<double> secant(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) secant[i] = (values_[i + 1] - values_[i]) / (x_[i + 1] - x_[i]);
  slope_.assign(n, 0.0);
  slope_[0] = secant[0];
  slope_[n - 1] = secant[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (secant[i - 1] * secant[i] <= 0) continue;
    const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
    const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
    slope_[i] = (w0 + w1) / (w0 / secant[i - 1] + w1 / secant[i]);
  }
  // Flat at the last node, which the response levels out to (within the monotone region: 0 <= 3× the secant).
  slope_[n - 1] = 0.0;

  // Half width: where the interpolant crosses 1/2, by bisection on the node interval that brackets it.
  std::size_t k = 1;
  while (values_[k] >= 0.5) ++k;
  double lo = sigma_px_[k - 1], hi = sigma_px_[k];
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (at(mid) >= 0.5 ? lo : hi) = mid;
  }
  half_width_px_ = 0.5 * (lo + hi);
}

FocusResponseTable::Value FocusResponseTable::at_squared(double sigma2_px2) const {
  const std::size_t n = x_.size();
  if (!(sigma2_px2 > 0)) return {1.0, slope_[0]};
  if (sigma2_px2 >= x_[n - 1]) return {values_[n - 1], 0.0};
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), sigma2_px2) - x_.begin()) - 1;
  const double h = x_[i + 1] - x_[i], t = (sigma2_px2 - x_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  const double g = h00 * values_[i] + h10 * h * slope_[i] + h01 * values_[i + 1] + h11 * h * slope_[i + 1];
  const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t, d11 = 3 * t2 - 2 * t;
  const double dg = (d00 * values_[i] + d01 * values_[i + 1]) / h + d10 * slope_[i] + d11 * slope_[i + 1];
  return {g, dg};
}

}  // namespace focusdepth
