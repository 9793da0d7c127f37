#include "sim/sensor_noise.hpp"

#include <algorithm>
#include <cmath>


namespace focusdepth {

SensorNoiseParams SensorNoiseParams::from_yaml(YamlSection& section) {
  SensorNoiseParams p;
  p.full_well_e = section.get<double>("full_well_e", p.full_well_e, {1.0, 1e8});
  p.read_noise_e = section.get<double>("read_noise_e", p.read_noise_e, {0.0, 1e5});
  p.exposure = section.get<double>("exposure", p.exposure, {1e-4, 100.0});
  p.gain = section.get<double>("gain", p.gain, {1e-3, 1e3});
  section.finish();
  return p;
}

double SensorNoiseParams::variance_dn2(double dn) const {
  const double k = dn_per_electron();
  const double electrons = std::max(0.0, dn / k);
  return (electrons + read_noise_e * read_noise_e) * k * k;
}

namespace {

// xorshift64*: a fast, well-mixed 64-bit generator (Vigna 2016); the state must not be 0.
struct XorShift64Star {
  std::uint64_t state;
  std::uint64_t next() {
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return state * 0x2545F4914F6CDD1DULL;
  }
};

// A unit normal deviate approximated by the sum of four 16-bit uniforms (Irwin–Hall, n = 4): mean 0, variance 1,
// tails cut at ±3.46 sigma, which a sensor simulation does not miss; one generator step per pixel.
float approximate_normal(XorShift64Star& rng) {
  const std::uint64_t r = rng.next();
  const auto sum = static_cast<std::int32_t>((r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) + (r >> 48));
  constexpr std::int32_t kTwiceMean = 4 * 65535;               // 2·(4·65535/2), kept integral
  constexpr float kInvStd = 1.0f / 37837.23f;                   // 1/sqrt(4·(65536² − 1)/12)
  return static_cast<float>(2 * sum - kTwiceMean) * (0.5f * kInvStd);
}

}  // namespace

cv::Mat apply_sensor_noise(const cv::Mat& irradiance, const SensorNoiseParams& params, std::uint64_t seed) {
  CV_Assert(irradiance.type() == CV_32FC1);
  XorShift64Star rng{seed == 0 ? 0x9E3779B97F4A7C15ULL : seed};
  const float e_per_unit = static_cast<float>(params.electrons_per_unit());
  const float dn_per_e = static_cast<float>(params.dn_per_electron());
  const float read2 = static_cast<float>(params.read_noise_e * params.read_noise_e);
  cv::Mat out(irradiance.size(), CV_8UC1);
  for (int y = 0; y < irradiance.rows; ++y) {
    const float* in = irradiance.ptr<float>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < irradiance.cols; ++x) {
      const float electrons = std::max(0.0f, in[x]) * e_per_unit;
      const float noisy = electrons + std::sqrt(electrons + read2) * approximate_normal(rng);  // shot + read noise
      // Round half up after clamping (exact for the non-negative range): the 8-bit quantisation.
      o[x] = static_cast<std::uint8_t>(std::clamp(noisy * dn_per_e, 0.0f, 255.0f) + 0.5f);
    }
  }
  return out;
}

}  // namespace focusdepth
