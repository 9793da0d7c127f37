// lens_control --config deploy/config/local.yaml [--device PATH|usb|auto]
// The lens driver's process: LensCommand in, LensState out. Exit 0 on SIGINT/SIGTERM, 2 on a bad command line or
// configuration, 1 when DDS cannot start.
#include <cstdio>

#include "dds/service_main.hpp"
#include "lens/lens_discovery.hpp"
#include "program/version.hpp"
#include "lens_control_node.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("lens_control", argc, argv, {{"--device", "PATH", false}}, [](ServiceContext& ctx) {
    YamlSection own_section = ctx.deployment.section("lens_control", true);
    LensControlConfig config = LensControlConfig::from_yaml(own_section);
    if (const auto it = ctx.options.find("--device"); it != ctx.options.end()) config.lens.device = it->second;
    LensSession lens(config.lens, [](const std::string& device) { return open_lens_transport(device); });
    LensControlNode node(ctx.dds, config, lens);
    std::fprintf(stderr, "lens_control: running, version %s\n", kVersion);
    node.run(ctx.stop);
    std::fprintf(stderr, "lens_control: stopped\n");
  });
}
