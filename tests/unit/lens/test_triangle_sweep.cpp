// TriangleSweep: the continuous-sweep waveform and the focal power a free-running frame saw.
#include <gtest/gtest.h>

#include <stdexcept>

#include "lens/triangle_sweep.hpp"

namespace focusdepth {
namespace {

TEST(TriangleSweep, RampsUpThenDownOncePerPeriod) {
  const TriangleSweep w(10.0, 20.0, 0.2, 1.0);  // 10 → 20 dpt in 100 ms, back in 100 ms, starting at t = 1 s
  EXPECT_DOUBLE_EQ(w.power_at(1.0), 10.0);
  EXPECT_NEAR(w.power_at(1.05), 15.0, 1e-9);
  EXPECT_NEAR(w.power_at(1.1), 20.0, 1e-9);
  EXPECT_NEAR(w.power_at(1.15), 15.0, 1e-9);
  EXPECT_NEAR(w.power_at(1.2), 10.0, 1e-9);
  EXPECT_NEAR(w.power_at(0.95), 15.0, 1e-9);  // before the origin: the previous cycle's falling half
  EXPECT_TRUE(w.rising_at(1.01));
  EXPECT_FALSE(w.rising_at(1.11));
  EXPECT_NEAR(w.next_fall_start_s(1.01), 1.1, 1e-12);
  EXPECT_NEAR(w.next_fall_start_s(1.12), 1.3, 1e-12);
}

TEST(TriangleSweep, MeanOverAnIntervalIsTheExactIntegral) {
  const TriangleSweep w(10.0, 20.0, 0.2);
  EXPECT_NEAR(w.mean_power(0.0, 0.1), 15.0, 1e-9);   // a rising half
  EXPECT_NEAR(w.mean_power(0.0, 0.2), 15.0, 1e-9);   // a whole cycle
  EXPECT_NEAR(w.mean_power(0.0, 2.0), 15.0, 1e-9);   // ten
  EXPECT_NEAR(w.mean_power(0.09, 0.02), 19.5, 1e-9);  // across the top: 19..20..19
  EXPECT_NEAR(w.mean_power(0.02, 0.01), w.power_at(0.025), 1e-9);  // linear piece: the midpoint value
  // Against a fine Riemann sum over an awkward interval spanning cycles.
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += w.power_at(0.137 + 0.5 * (i + 0.5) / n);
  EXPECT_NEAR(w.mean_power(0.137, 0.5), sum / n, 1e-6);
  EXPECT_DOUBLE_EQ(w.mean_power(0.05, 0.0), w.power_at(0.05));
}

TEST(TriangleSweep, AFrameSeesTheLaggedWaveformOverItsExposure) {
  const TriangleSweep w(10.0, 20.0, 0.2);
  // Exposure 2 ms from t = 50 ms, lens 3 ms late: it saw the drive of 47..49 ms.
  EXPECT_NEAR(w.frame_power(0.050, 0.002, 0.003), w.power_at(0.048), 1e-9);
  EXPECT_LT(w.frame_power(0.050, 0.002, 0.003), w.frame_power(0.050, 0.002, 0.0));  // rising: lag = lower power
}

TEST(TriangleSweep, RejectsABadWaveform) {
  EXPECT_THROW(TriangleSweep(20.0, 10.0, 0.2), std::invalid_argument);
  EXPECT_THROW(TriangleSweep(10.0, 20.0, 0.0), std::invalid_argument);
  EXPECT_THROW(TriangleSweep(10.0, 20.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace focusdepth
