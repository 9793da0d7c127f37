#pragma once
// The camera sensor between the optics and the 8-bit frame: irradiance → electrons → photon (shot) and read noise →
// digital numbers → 8-bit quantisation. Shot noise is Poisson; at the tens of electrons and more of a lit scene a
// Gaussian of variance equal to the mean is indistinguishable from it and much cheaper.
#include <opencv2/core.hpp>

#include <cstdint>

#include "config/yaml_section.hpp"

namespace focusdepth {

struct SensorNoiseParams {
  double full_well_e = 10000.0;  // electrons at which the pixel saturates (DN 255 at gain 1)
  double read_noise_e = 6.0;     // read noise, electrons RMS
  double exposure = 0.8;         // electrons collected from a white (1.0) surface, as a fraction of full_well_e
  double gain = 1.0;             // DN per electron, in units of 255 / full_well_e

  // The `noise:` block; each key optional (default above), range-checked; calls section.finish().
  static SensorNoiseParams from_yaml(YamlSection& section);

  double electrons_per_unit() const { return exposure * full_well_e; }  // electrons for irradiance 1.0
  double dn_per_electron() const { return gain * 255.0 / full_well_e; }
  // The variance in DN² of a pixel whose noise-free value is `dn` (before quantisation): (e + read²)·(DN/e)².
  double variance_dn2(double dn) const;
};

// irradiance: CV_32F, 1.0 = a white surface. Returns CV_8U: round(clamp(DN + noise)). The noise is drawn from an
// generator seeded with `seed` only, so equal seeds give equal frames on any thread.
cv::Mat apply_sensor_noise(const cv::Mat& irradiance, const SensorNoiseParams& params, std::uint64_t seed);

}  // namespace focusdepth
