// depth_fit --config deploy/config/local.yaml [--png-dir DIR]
// Sweeps of focus measures in, depth maps out. Exit 0 on SIGINT/SIGTERM, 2 on a bad command line or
// configuration, 1 when DDS cannot start.
#include <csignal>
#include <cstdio>
#include <string>

#include "config/deployment_file.hpp"
#include "config/config_error.hpp"
#include "depth_fit_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace focusdepth;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string config_path, png_dir;
  bool bad = argc % 2 == 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--config") config_path = argv[i + 1];
    else if (key == "--png-dir") png_dir = argv[i + 1];
    else bad = true;
  }
  if (config_path.empty() || bad) {
    std::fprintf(stderr, "usage: depth_fit --config FILE [--png-dir DIR]\n");
    return 2;
  }
  try {
    YamlSection root = load_deployment(config_path);
    YamlSection dds_section = root.section("dds", true);
    YamlSection own_section = root.section("depth_fit", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    DepthFitConfig config = DepthFitConfig::from_yaml(own_section);
    if (!png_dir.empty()) config.png_dir = png_dir;  // the command line wins, e.g. the demo's out/
    DepthFitNode node(dds, config);
    std::fprintf(stderr, "depth_fit: ready\n");
    node.spin(g_stop);
  } catch (const InputError& e) {
    std::fprintf(stderr, "depth_fit: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "depth_fit: %s\n", e.what());
    return 1;
  }
  return 0;
}
