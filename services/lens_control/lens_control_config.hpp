#pragma once
// The `lens_control:` section of a deployment: how to reach and drive the lens (LensSessionOptions) and the
// service's own periods. Every key range-checked, unknown keys rejected.
#include "config/yaml_section.hpp"
#include "lens/lens_session.hpp"

namespace focusdepth {

struct LensControlConfig {
  LensSessionOptions lens;
  double health_period_s = 1.0;     // ServiceHealth + temperature
  double reconnect_period_s = 2.0;  // a lost lens is looked for again this often
  int instance = 0;

  static LensControlConfig from_yaml(YamlSection& section);  // calls finish()
};

}  // namespace focusdepth
