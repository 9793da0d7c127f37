#include "lens_control/lens_control_config.hpp"

namespace focusdepth {

LensControlConfig LensControlConfig::from_yaml(YamlSection& s) {
  LensControlConfig c;
  LensSessionOptions& lens = c.lens;
  lens.device = s.require<std::string>("device");
  const std::string fw = s.choice("firmware", {"auto", "A", "B", "C", "E", "F"}, "auto");
  if (fw != "auto") lens.firmware = lens_firmware_from_letter(fw[0]);
  if (s.has("temperature_limits_c")) {
    const auto limits = s.list<double>("temperature_limits_c", Range<double>{-40.0, 120.0});
    if (limits.size() != 2 || !(limits[0] < limits[1])) {
      s.fail("temperature_limits_c", "expected [lower, upper] with lower < upper");
    }
    lens.temperature_lower_c = limits[0];
    lens.temperature_upper_c = limits[1];
  }
  lens.settle_time_s = s.get<double>("settle_time_s", lens.settle_time_s, Range<double>{0.0, 1.0});
  lens.reply_timeout_s = s.get<double>("reply_timeout_s", lens.reply_timeout_s, Range<double>{0.001, 5.0});
  lens.attempts = s.get<int>("attempts", lens.attempts, Range<int>{1, 10});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, Range<double>{0.05, 60.0});
  c.reconnect_period_s = s.get<double>("reconnect_period_s", c.reconnect_period_s, Range<double>{0.05, 600.0});
  c.instance = s.get<int>("instance", c.instance, Range<int>{0, 1 << 20});
  s.finish();
  return c;
}

}  // namespace focusdepth
