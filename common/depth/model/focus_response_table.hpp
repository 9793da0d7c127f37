#pragma once
// A measured focus response g(σ): the focus measure's value on a textured surface as a function of its geometric
// blur σ (px, eq. 3.25), normalised to 1 in focus and 0 at the largest blur measured — what `focusdepth calibrate`
// measures from target sweeps (calibration/focus_response.hpp) and the model fit uses instead of the built-in
// lognormal (focus_curve_model.hpp). A real lens's defocus is a softened disk, not the Gaussian the lognormal was
// chosen on: a pillbox's response is flat near focus and falls faster, which the lognormal cannot take.
//
// Tabulated on nodes σ_0 = 0 < σ_1 < … with values 1 = g_0 ≥ g_1 ≥ … ≥ 0 (monotone: blur never helps), and
// interpolated by the monotone cubic Hermite interpolant (Fritsch–Carlson) in σ², not σ: g is even in σ, so in σ²
// it is smooth through focus with a finite slope, and the fit's Gauss–Newton steps need dg/dσ² there. Beyond the
// last node g is its last value (flat): no blur measured there, no information.
#include <vector>

namespace focusdepth {

class FocusResponseTable {
 public:
  // Throws InputError (without a location: the caller names the file and key) unless there are at least 3 nodes,
  // sigma_px starts at 0 and strictly increases, values.size() == sigma_px.size(), values[0] == 1, the values do
  // not increase and all lie in [0, 1], and the response falls below one half somewhere.
  FocusResponseTable(std::vector<double> sigma_px, std::vector<double> values);

  // g and dg/d(σ²) at σ² = sigma2_px2 (>= 0).
  struct Value {
    double g, dg_dsigma2;
  };
  Value at_squared(double sigma2_px2) const;
  double at(double sigma_px) const { return at_squared(sigma_px * sigma_px).g; }

  // The blur at which the response falls to one half (px): the table's width, the w the model's kernel width means
  // (focus_curve_model.hpp scales σ by w_half/w, so w = half_width_px() is the table itself).
  double half_width_px() const { return half_width_px_; }

  const std::vector<double>& sigma_px() const { return sigma_px_; }
  const std::vector<double>& values() const { return values_; }

 private:
  std::vector<double> sigma_px_, values_;
  std::vector<double> x_;      // σ² of the nodes
  std::vector<double> slope_;  // dg/dσ² at the nodes (Fritsch–Carlson)
  double half_width_px_ = 0;
};

}  // namespace focusdepth
