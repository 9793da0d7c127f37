// lens_control: lens_control --config deploy/config/local.yaml [--device PATH]
#include <atomic>
#include <csignal>
#include <iostream>

#include "config/deployment_file.hpp"
#include "lens_control_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
}

int main(int argc, char** argv) {
  using namespace focusdepth;
  const char* usage = "usage: lens_control --config DEPLOYMENT.yaml [--device PATH]\n";
  std::string config_path, device;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if ((key != "--config" && key != "--device") || i + 1 >= argc) {
      std::cerr << "lens_control: bad option " << key << "\n" << usage;
      return 2;
    }
    (key == "--config" ? config_path : device) = argv[++i];
  }
  if (config_path.empty()) {
    std::cerr << usage;
    return 2;
  }
  try {
    YamlSection root = load_deployment(config_path);
    YamlSection dds_section = root.section("dds", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    YamlSection lens_section = root.section("lens_control", true);
    LensControlConfig config = LensControlConfig::from_yaml(lens_section);
    if (!device.empty()) config.device = device;
    std::signal(SIGINT, [](int) { g_stop = true; });
    std::signal(SIGTERM, [](int) { g_stop = true; });
    LensControlCore core(config);
    LensControlNode node(dds, core);
    std::cerr << "lens_control: running" << std::endl;
    node.run(g_stop);
  } catch (const InputError& e) {
    std::cerr << "lens_control: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lens_control: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "lens_control: stopped" << std::endl;
  return 0;
}
