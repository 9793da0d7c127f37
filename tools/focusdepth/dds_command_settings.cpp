#include "dds_command_settings.hpp"

#include "config/deployment_file.hpp"
#include "program/data_dir.hpp"

namespace focusdepth {

DdsSettings command_dds_settings(const std::optional<std::string>& config) {
  if (config) {
    YamlSection root = load_deployment(*config);
    YamlSection dds = root.section("dds", true);
    return DdsSettings::from_yaml(dds);
  }
  return DdsSettings::from_environment(data_file("dds/local.xml"));
}

}  // namespace focusdepth
