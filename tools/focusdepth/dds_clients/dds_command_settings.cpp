#include "focusdepth/dds_clients/dds_command_settings.hpp"

#include "config/deployment_file.hpp"
#include "program/data_dir.hpp"

namespace focusdepth {

DdsSettings command_dds_settings(const std::optional<std::string>& config) {
  if (config) {
    YamlSection root = load_deployment(*config);
    YamlSection dds = root.section("dds", true);
    DdsSettings settings = DdsSettings::from_yaml(dds);
    // A tool is not the service the deployment may name: it joins with its own role (record, replay, ...).
    settings.security.identity.clear();
    return settings;
  }
  return DdsSettings::from_environment(data_file("dds/local.xml"));
}

}  // namespace focusdepth
