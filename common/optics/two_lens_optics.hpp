#pragma once
// The thesis's two-thin-lens camera (section 3.1.1, fig. 3-1; section 3.3.2, fig. 3-16): an active lens of focal
// power P2 in front, an ordinary lens f1 at D2 behind it, the sensor at D1 behind that. Object and focal-plane
// distances are measured from the active lens. Valid for objects beyond the active lens's focal length (a few cm);
// every distance argument must be > 0 (+infinity is allowed for objects), else std::invalid_argument.
#include "optics/optics_params.hpp"

namespace focusdepth {

// The range of object distances whose geometric blur stays within a threshold around one focal plane.
struct DepthOfField {
  double near_m;
  double far_m;  // may be +infinity (the plane is at or beyond the hyperfocal distance)
};

class TwoLensOptics {
 public:
  explicit TwoLensOptics(const OpticsParams& p = {});

  const OpticsParams& params() const { return params_; }

  // β of eq. 3.11: 1 / (D2 − D1·f1/(D1−f1)), in diopters.
  double beta_dpt() const { return beta_dpt_; }

  // Eq. 3.11: the active lens's focal power that puts the focal plane at plane_m, 1/f2 = 1/i + β.
  double focal_power_dpt(double plane_m) const;
  // The inverse: i = 1/(P − β). P == β focuses at +infinity; P < β has no real focal plane (std::domain_error).
  double plane_for_focal_power_m(double power_dpt) const;

  // Eq. 3.25, geometric blur-circle radius in pixels of an object at object_m with the focus at plane_m:
  //   σ = (R/d)·|A − (A+1)/(B+1 − 1/(f1·Δ + A/(AB−1)))|,  A = D1/f1 − 1, B = D2/f1 − 1, Δ = 1/i − 1/o (eq. 3.23).
  // (f1·β = A/(AB−1), so the inner term is f1·(Δ+β).) Zero at Δ = 0.
  double blur_radius_px(double object_m, double plane_m) const;
  // The PSF's Gaussian sigma: hypot(eq. 3.25, blur_floor_px).
  double total_blur_px(double object_m, double plane_m) const;
  // The same for an active-lens power instead of a focal plane: Δ = (P − β) − 1/o. A power below β focuses "beyond
  // infinity" (1/i < 0), which a liquid lens can be driven to and eq. 3.25 still describes.
  double blur_radius_px_at_power(double object_m, double power_dpt) const;
  double total_blur_px_at_power(double object_m, double power_dpt) const;

  // Section 3.1.1 / eq. 3.3 and 3.8: solve blur_radius_px(o, plane) = threshold on each side of the plane. The
  // geometric blur is compared (as the thesis compares r with the pixel), not the floor. In diopters the depth of
  // field is the same around every plane (eq. 3.8: 1/o − 1/i does not depend on i), so in metres it grows as i².
  DepthOfField depth_of_field(double plane_m, double blur_threshold_px = 1.0) const;

  // 1/o − 1/i at the near (negative) and far (positive) edge of the depth of field, in diopters: eq. 3.8.
  double depth_of_field_near_dpt(double blur_threshold_px = 1.0) const;
  double depth_of_field_far_dpt(double blur_threshold_px = 1.0) const;

  // Image size on the sensor / object size, for an object at object_m with the focus on it.
  // Ray-transfer matrices, ray (height y, angle θ), propagation T(z) = [1 z; 0 1], thin lens L(f) = [1 0; −1/f 1]:
  //   object → lens 1:  M = T(D2)·L(f2)·T(o),  M12 = o·(1 − D2·P2) + D2.
  // The aperture stop is the ordinary lens, so the chief ray crosses it at height 0; with det M = 1 its angle there
  // is −y/M12, and it meets the sensor at −D1·y/M12. Magnification m = −D1 / (o·(1 − D2·P2) + D2).
  // In focus (P2 = 1/o + β): m = D1 / (o·(D2·β − 1)) = effective_focal_length_m() / o, an erect image for D2·β > 1.
  double magnification(double object_m) const;
  // The same with the focus at plane_m (chief-ray magnification: focus breathing of the two-lens system).
  double magnification(double object_m, double plane_m) const;
  // The same for an active-lens power (which may focus beyond infinity): D1 / |o·(1 − D2·P2) + D2|.
  double magnification_at_power(double object_m, double power_dpt) const;
  // D1 / (D2·β − 1): the pinhole distance that gives the in-focus magnification above (≈ 54.9 mm by default).
  double effective_focal_length_m() const;

 private:
  // Signed D1/a − 1 of eq. 3.16 (zero in focus), for Δ = 1/i − 1/o.
  double defocus_ratio(double delta_dpt) const;
  // The Δ at which defocus_ratio equals `ratio` (the inverse used for the depth of field).
  double delta_for_defocus_ratio(double ratio) const;

  OpticsParams params_;
  double f1_m_, d1_m_, d2_m_, r_m_, pitch_m_;
  double beta_dpt_;
};

}  // namespace focusdepth
