#include <gtest/gtest.h>

#include "brake/brake_params.hpp"
#include "brake/depth_watchdog.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;

TEST(BrakeParams, ReadsAndRangeChecks) {
  auto s = YamlSection::from_string("roi_x0: 0.1\nmin_pixels: 40\ndeceleration_mps2: 7.5\n", "b.yaml");
  const BrakeParams p = BrakeParams::from_yaml(s);
  s.finish();
  EXPECT_DOUBLE_EQ(p.obstacle.roi.x0, 0.1);
  EXPECT_EQ(p.obstacle.min_pixels, 40);
  EXPECT_DOUBLE_EQ(p.stopping.deceleration_mps2, 7.5);
  auto bad = YamlSection::from_string("deceleration_mps2: 0\n", "b.yaml");
  EXPECT_THROW(BrakeParams::from_yaml(bad), ConfigError);
  auto inverted = YamlSection::from_string("roi_x0: 0.8\nroi_x1: 0.2\n", "b.yaml");
  try {
    BrakeParams::from_yaml(inverted);
    FAIL() << "inverted ROI accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("roi_x1"), std::string::npos) << e.what();
  }
}

TEST(DepthWatchdog, ExpiresAfterDeadlineAndRearmsOnMap) {
  const DepthWatchdog::Clock::time_point t0{};
  DepthWatchdog w(500ms, 3s, t0);
  EXPECT_FALSE(w.ever_received());
  EXPECT_FALSE(w.expired(t0 + 2900ms));
  EXPECT_TRUE(w.expired(t0 + 3001ms));
  w.on_map(t0 + 3100ms);
  EXPECT_TRUE(w.ever_received());
  EXPECT_FALSE(w.expired(t0 + 3500ms));
  EXPECT_TRUE(w.expired(t0 + 3601ms));
  EXPECT_EQ(w.due(), t0 + 3600ms);
}
