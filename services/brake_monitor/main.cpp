// brake_monitor --config deploy/config/local.yaml
// Depth maps and vehicle state in, brake decisions out (and one line per decision on stdout). Exit 0 on
// SIGINT/SIGTERM, 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <cstdio>

#include "brake_monitor_node.hpp"
#include "dds/service_main.hpp"
#include "program/version.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("brake_monitor", argc, argv, {}, [](ServiceContext& ctx) {
    YamlSection own_section = ctx.deployment.section("brake_monitor", true);
    const BrakeMonitorConfig config = BrakeMonitorConfig::from_yaml(own_section);
    BrakeMonitorNode node(ctx.dds, config);
    std::fprintf(stderr, "brake_monitor: ready, version %s\n", kVersion);
    node.spin(ctx.stop);
  });
}
