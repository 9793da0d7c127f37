#pragma once
// The simulator's defocus PSF shapes. The thesis models defocus as a Gaussian (section 3.3.2), which the estimator
// also assumes; a real lens's defocus is closer to the aperture's disk (a pillbox of the eq. 3.25 radius) softened
// by aberrations and diffraction. Rendering with a shape the estimator does not assume is how its accuracy is
// measured without tuning it to its own simulator.
//   gaussian          sigma = hypot(eq. 3.25 radius, blur floor) (the default, defocus_blur.hpp)
//   pillbox           the disk of the eq. 3.25 radius, anti-aliased (area coverage of each pixel); no floor
//   pillbox_gaussian  that disk convolved with a Gaussian of the blur floor
//   measured          radial profiles tabulated per eq. 3.25 radius, from a file (MeasuredPsf)
#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"

namespace focusdepth {

enum class PsfShape { gaussian, pillbox, pillbox_gaussian, measured };

// "gaussian", "pillbox", "pillbox_gaussian", "measured"; std::invalid_argument naming the choices otherwise.
PsfShape parse_psf_shape(const std::string& name);
const char* psf_shape_name(PsfShape shape);

// A measured PSF: for each of a few blur radii (eq. 3.25, px), its radial profile sampled every `radius_step_px`
// from the centre. File format (YAML):
//   radius_step_px: 0.25            # spacing of the profile samples, px (> 0)
//   profiles:                       # ascending blur_radius_px, at least one
//     - blur_radius_px: 0           # the eq. 3.25 radius this profile was measured at (>= 0)
//       values: [1.0, 0.2, 0.0]     # PSF at 0, step, 2·step, … px from the centre (>= 0, any scale; linear in
//                                   #   between, zero beyond the last); normalised to unit sum when rendered
// Between two tabulated radii the PSF is the blend, by the radius's position between them, of both profiles each
// stretched to the wanted radius (so a table of disks gives a disk at every radius, not a sum of two); beyond the
// table the nearest profile is stretched. A profile at radius 0 is never stretched (it is the in-focus PSF).
class MeasuredPsf {
 public:
  // ConfigError naming the file and key on bad content.
  static MeasuredPsf load(const std::string& path);
  static MeasuredPsf from_yaml(YamlSection& root);

  // The kernel for blur radius radius_px, CV_32F, odd square, unit sum.
  cv::Mat kernel(double radius_px) const;
  // Half the kernel's width for radius_px.
  int half_width_px(double radius_px) const;

  struct Profile {
    double blur_radius_px;
    std::vector<double> values;
  };
  const std::vector<Profile>& profiles() const { return profiles_; }
  double radius_step_px() const { return step_px_; }

 private:
  // Profile i at distance rho (px) from the centre, stretched from its own radius to radius_px.
  double stretched(std::size_t i, double radius_px, double rho_px) const;
  double scale(std::size_t i, double radius_px) const;

  double step_px_ = 1.0;
  std::vector<Profile> profiles_;
};

struct DefocusPsf {
  PsfShape shape = PsfShape::gaussian;
  std::shared_ptr<const MeasuredPsf> measured;  // shape == measured only
};

// Writes into dst the region `want` of src (CV_32F, any channels) blurred by `psf` for a geometric blur radius
// radius_px (eq. 3.25) and a blur floor floor_px (a Gaussian sigma), like defocus_blur: content beyond src is
// zero, give src a margin of defocus_psf_margin_px around `want`. Large kernels are applied by DFT (cv::filter2D).
void defocus_psf_blur(const cv::Mat& src, cv::Mat& dst, const DefocusPsf& psf, double radius_px, double floor_px,
                      cv::Rect want);
// Pixels the PSF spreads a surface by.
int defocus_psf_margin_px(const DefocusPsf& psf, double radius_px, double floor_px);
// The kernel of a non-Gaussian shape, CV_32F, odd square, unit sum (1×1 when it is the identity).
cv::Mat defocus_psf_kernel(const DefocusPsf& psf, double radius_px, double floor_px);
// The anti-aliased disk of radius_px: each pixel's value is the disk's area over the pixel's square, normalised.
// A radius below half a pixel is the identity.
cv::Mat pillbox_kernel(double radius_px);

}  // namespace focusdepth
