#include <gtest/gtest.h>

#include <cmath>

#include "sim/sensor_noise.hpp"

using namespace focusdepth;

namespace {

void mean_and_variance(const cv::Mat& frame, double& mean, double& variance) {
  cv::Scalar m, s;
  cv::meanStdDev(frame, m, s);
  mean = m[0];
  variance = s[0] * s[0];
}

}  // namespace

TEST(SensorNoise, ShotAndReadNoiseAsConfigured) {
  // exposure 0.8 of a 10000 e⁻ well at irradiance 0.5: 4000 e⁻ → 4000·255/10000 = 102 DN; variance
  // (4000 + 6²)·0.0255² = 2.624 DN², plus 1/12 DN² of quantisation.
  SensorNoiseParams p;
  const cv::Mat flat(400, 400, CV_32FC1, cv::Scalar(0.5));
  double mean = 0, variance = 0;
  mean_and_variance(apply_sensor_noise(flat, p, 1), mean, variance);
  EXPECT_NEAR(mean, 102.0, 0.05);
  EXPECT_NEAR(variance, p.variance_dn2(102.0) + 1.0 / 12.0, 0.1 * 2.7);
  EXPECT_NEAR(p.variance_dn2(102.0), 2.624, 0.001);

  // Read noise and gain: 100 e⁻ at 10× gain (0.255 DN/e⁻) → 25.5 DN, variance (100 + 20²)·0.255² = 32.5 DN².
  p.exposure = 0.01;
  p.read_noise_e = 20;
  p.gain = 10;
  const cv::Mat dim(400, 400, CV_32FC1, cv::Scalar(1.0));
  mean_and_variance(apply_sensor_noise(dim, p, 2), mean, variance);
  EXPECT_NEAR(mean, 25.5, 0.1);
  EXPECT_NEAR(variance, 32.5, 0.08 * 32.5);
}

TEST(SensorNoise, DeterministicPerSeedAndClipped) {
  const SensorNoiseParams p;
  cv::Mat ramp(64, 256, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(x) / 128.0f;  // up to 2× white
  const cv::Mat a = apply_sensor_noise(ramp, p, 7), b = apply_sensor_noise(ramp, p, 7), c = apply_sensor_noise(ramp, p, 8);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  // Saturated (beyond the full well) pixels are 255, black ones near 0.
  EXPECT_EQ(a.at<std::uint8_t>(10, 255), 255);
  EXPECT_LE(a.at<std::uint8_t>(10, 0), 1);
}

TEST(SensorNoiseYaml, ReadsAndRejects) {
  auto root = YamlSection::from_string("noise: {full_well_e: 20000, read_noise_e: 3, exposure: 0.5, gain: 2}\n", "n");
  auto s = root.section("noise");
  const auto p = SensorNoiseParams::from_yaml(s);
  EXPECT_DOUBLE_EQ(p.full_well_e, 20000);
  EXPECT_DOUBLE_EQ(p.read_noise_e, 3);
  EXPECT_DOUBLE_EQ(p.exposure, 0.5);
  EXPECT_DOUBLE_EQ(p.gain, 2);
  auto bad = YamlSection::from_string("noise: {read_noise: 3}\n", "n");
  auto bs = bad.section("noise");
  EXPECT_THROW(SensorNoiseParams::from_yaml(bs), ConfigError);
  auto negative = YamlSection::from_string("noise: {full_well_e: -5}\n", "n");
  auto ns = negative.section("noise");
  EXPECT_THROW(SensorNoiseParams::from_yaml(ns), ConfigError);
}
