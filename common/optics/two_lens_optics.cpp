#include "optics/two_lens_optics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace focusdepth {
namespace {

void require_positive(double v, const char* what) {
  if (!(v > 0.0)) throw std::invalid_argument(std::string("TwoLensOptics: ") + what + " must be > 0, got " +
                                              std::to_string(v));
}

}  // namespace

TwoLensOptics::TwoLensOptics(const OpticsParams& p)
    : params_(p),
      f1_m_(p.focal_length_mm * 1e-3),
      d1_m_(p.sensor_distance_mm * 1e-3),
      d2_m_(p.lens_separation_mm * 1e-3),
      r_m_(p.aperture_radius_mm * 1e-3),
      pitch_m_(p.pixel_pitch_um * 1e-6) {
  require_positive(f1_m_, "focal_length_mm");
  require_positive(r_m_, "aperture_radius_mm");
  require_positive(pitch_m_, "pixel_pitch_um");
  if (!(d1_m_ > f1_m_)) throw std::invalid_argument("TwoLensOptics: sensor_distance_mm must exceed focal_length_mm");
  const double conjugate_m = d1_m_ * f1_m_ / (d1_m_ - f1_m_);
  if (!(d2_m_ > conjugate_m))
    throw std::invalid_argument("TwoLensOptics: lens_separation_mm must exceed D1*f1/(D1-f1)");
  if (!(p.blur_floor_px >= 0.0)) throw std::invalid_argument("TwoLensOptics: blur_floor_px must be >= 0");
  beta_dpt_ = 1.0 / (d2_m_ - conjugate_m);  // eq. 3.11
}

double TwoLensOptics::focal_power_dpt(double plane_m) const {
  require_positive(plane_m, "plane distance");
  return 1.0 / plane_m + beta_dpt_;
}

double TwoLensOptics::plane_for_focal_power_m(double power_dpt) const {
  const double inverse_plane = power_dpt - beta_dpt_;
  if (inverse_plane < 0.0)
    throw std::domain_error("TwoLensOptics: focal power " + std::to_string(power_dpt) +
                            " dpt is below beta = " + std::to_string(beta_dpt_) + " dpt: no real focal plane");
  if (inverse_plane == 0.0) return std::numeric_limits<double>::infinity();
  return 1.0 / inverse_plane;
}

// The image of lens 2 lies at b = 1/(Δ+β) behind it (eq. 3.19, 1/b2 = 1/f2 − 1/o with 1/f2 = 1/i + β), which is an
// object at D2 − b for lens 1; its image a gives D1/a − 1 = A − D1/(D2 − b) (eq. 3.21–3.22). Written with
// x = Δ+β as A − D1·x/(D2·x − 1) it stays finite through x = 0 (object at the active lens's focal point).
double TwoLensOptics::defocus_ratio(double delta_dpt) const {
  const double a = d1_m_ / f1_m_ - 1.0;  // A of eq. 3.23
  const double x = delta_dpt + beta_dpt_;
  return a - d1_m_ * x / (d2_m_ * x - 1.0);
}

// Inverse of defocus_ratio, which rises monotonically in Δ (derivative D1/(D2·x − 1)²): with c = A − ratio,
// D1·x = c·(D2·x − 1) gives x = c / (c·D2 − D1).
double TwoLensOptics::delta_for_defocus_ratio(double ratio) const {
  const double a = d1_m_ / f1_m_ - 1.0;
  const double c = a - ratio;
  return c / (c * d2_m_ - d1_m_) - beta_dpt_;
}

double TwoLensOptics::blur_radius_px(double object_m, double plane_m) const {
  require_positive(object_m, "object distance");
  require_positive(plane_m, "plane distance");
  const double delta = 1.0 / plane_m - 1.0 / object_m;  // Δ of eq. 3.23
  return r_m_ / pitch_m_ * std::abs(defocus_ratio(delta));  // eq. 3.16 / 3.25
}

double TwoLensOptics::total_blur_px(double object_m, double plane_m) const {
  return std::hypot(blur_radius_px(object_m, plane_m), params_.blur_floor_px);
}

double TwoLensOptics::blur_radius_px_at_power(double object_m, double power_dpt) const {
  require_positive(object_m, "object distance");
  const double delta = (power_dpt - beta_dpt_) - 1.0 / object_m;  // eq. 3.11 gives 1/i = P − β
  return r_m_ / pitch_m_ * std::abs(defocus_ratio(delta));
}

double TwoLensOptics::total_blur_px_at_power(double object_m, double power_dpt) const {
  return std::hypot(blur_radius_px_at_power(object_m, power_dpt), params_.blur_floor_px);
}

double TwoLensOptics::depth_of_field_far_dpt(double blur_threshold_px) const {
  require_positive(blur_threshold_px, "blur threshold");
  return delta_for_defocus_ratio(blur_threshold_px * pitch_m_ / r_m_);
}

double TwoLensOptics::depth_of_field_near_dpt(double blur_threshold_px) const {
  require_positive(blur_threshold_px, "blur threshold");
  const double ratio = blur_threshold_px * pitch_m_ / r_m_;
  // Beyond A the near edge would need the object behind the active lens: the threshold is meaninglessly large.
  if (ratio >= d1_m_ / f1_m_ - 1.0)
    throw std::invalid_argument("TwoLensOptics: blur threshold " + std::to_string(blur_threshold_px) +
                                " px exceeds the largest blur this optics can produce");
  return delta_for_defocus_ratio(-ratio);
}

DepthOfField TwoLensOptics::depth_of_field(double plane_m, double blur_threshold_px) const {
  require_positive(plane_m, "plane distance");
  const double inverse_plane = 1.0 / plane_m;
  // Δ = 1/i − 1/o, so 1/o = 1/i − Δ on each edge (eq. 3.8).
  const double inverse_near = inverse_plane - depth_of_field_near_dpt(blur_threshold_px);
  const double inverse_far = inverse_plane - depth_of_field_far_dpt(blur_threshold_px);
  DepthOfField dof;
  dof.near_m = 1.0 / inverse_near;
  dof.far_m = inverse_far > 0.0 ? 1.0 / inverse_far : std::numeric_limits<double>::infinity();
  return dof;
}

double TwoLensOptics::magnification(double object_m, double plane_m) const {
  return magnification_at_power(object_m, focal_power_dpt(plane_m));
}

double TwoLensOptics::magnification_at_power(double object_m, double power_dpt) const {
  require_positive(object_m, "object distance");
  const double m12 = object_m * (1.0 - d2_m_ * power_dpt) + d2_m_;
  return std::abs(d1_m_ / m12);
}

double TwoLensOptics::magnification(double object_m) const {
  require_positive(object_m, "object distance");
  return effective_focal_length_m() / object_m;
}

double TwoLensOptics::effective_focal_length_m() const { return d1_m_ / (d2_m_ * beta_dpt_ - 1.0); }

}  // namespace focusdepth
