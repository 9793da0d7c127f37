// brake_monitor --config deploy/config/local.yaml
// Depth maps and vehicle state in, brake decisions out (and one line per decision on stdout). Exit 0 on
// SIGINT/SIGTERM, 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <csignal>
#include <cstdio>
#include <string>

#include "config/deployment_file.hpp"
#include "brake_monitor_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace focusdepth;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (argc != 3 || std::string(argv[1]) != "--config") {
    std::fprintf(stderr, "usage: brake_monitor --config FILE\n");
    return 2;
  }
  try {
    YamlSection root = load_deployment(argv[2]);
    YamlSection dds_section = root.section("dds", true);
    YamlSection own_section = root.section("brake_monitor", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    const BrakeMonitorConfig config = BrakeMonitorConfig::from_yaml(own_section);
    BrakeMonitorNode node(dds, config);
    std::fprintf(stderr, "brake_monitor: ready\n");
    node.spin(g_stop);
  } catch (const InputError& e) {
    std::fprintf(stderr, "brake_monitor: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brake_monitor: %s\n", e.what());
    return 1;
  }
  return 0;
}
