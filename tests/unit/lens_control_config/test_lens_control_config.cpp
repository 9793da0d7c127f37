// lens_control's `lens_control:` section: read, validated, unknown keys rejected.
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "lens_control/lens_control_config.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

TEST(LensControlConfig, ReadsAndValidatesTheSection) {
  YamlSection s = YamlSection::from_string(
      "device: /dev/ttyACM3\nfirmware: B\ntemperature_limits_c: [10, 50]\nsettle_time_s: 0.01\nattempts: 5\n",
      "dep.yaml");
  const LensSessionOptions c = LensControlConfig::from_yaml(s).lens;
  EXPECT_EQ(c.device, "/dev/ttyACM3");
  EXPECT_EQ(c.firmware, LensFirmware::B);
  EXPECT_EQ(c.temperature_lower_c, 10.0);
  EXPECT_EQ(c.temperature_upper_c, 50.0);
  EXPECT_EQ(c.driver_options().attempts, 5);
  EXPECT_EQ(c.driver_options().reply_timeout, 100ms);

  auto error_of = [](const std::string& yaml) {
    try {
      YamlSection bad = YamlSection::from_string(yaml, "dep.yaml");
      LensControlConfig::from_yaml(bad);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("firmware: A\n").find("device"), std::string::npos);
  EXPECT_NE(error_of("device: x\nfirmware: D\n").find("firmware"), std::string::npos);
  EXPECT_NE(error_of("device: x\ntemperature_limits_c: [50, 10]\n").find("lower < upper"), std::string::npos);
  EXPECT_NE(error_of("device: x\nattempts: 0\n").find("attempts"), std::string::npos);
  EXPECT_NE(error_of("device: x\nretries: 3\n").find("retries"), std::string::npos) << "unknown keys are errors";
}

TEST(LensControlConfig, ServicePeriodsAreItsOwn) {
  YamlSection s = YamlSection::from_string("device: auto\nhealth_period_s: 0.5\nreconnect_period_s: 3\ninstance: 2\n",
                                           "dep.yaml");
  const LensControlConfig c = LensControlConfig::from_yaml(s);
  EXPECT_EQ(c.lens.device, "auto");
  EXPECT_EQ(c.health_period_s, 0.5);
  EXPECT_EQ(c.reconnect_period_s, 3.0);
  EXPECT_EQ(c.instance, 2);
}

}  // namespace
}  // namespace focusdepth
