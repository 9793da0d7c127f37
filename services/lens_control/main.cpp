// lens_control --config deploy/config/local.yaml [--device PATH|usb|auto]
// The lens driver's process: LensCommand in, LensState out. Exit 0 on SIGINT/SIGTERM, 2 on a bad command line or
// configuration, 1 when DDS cannot start.
#include <string>

#include "dds/service_main.hpp"
#include "lens/lens_discovery.hpp"
#include "program/log.hpp"
#include "program/version.hpp"
#include "lens_control/lens_control_node.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("lens_control", argc, argv, {{"--device", "PATH", false}}, [](ServiceContext& ctx) {
    YamlSection own_section = ctx.deployment.section("lens_control", true);
    LensControlConfig config = LensControlConfig::from_yaml(own_section);
    if (const auto device = ctx.args.value("--device")) config.lens.device = *device;
    LensSession lens(config.lens, [](const std::string& device) { return open_lens_transport(device); });
    LensControlNode node(ctx.dds, config, lens);
    log_info("lens_control: running, version ", kVersion);
    // Ready once its DDS side exists and the first connect was tried (the node's constructor), whether or not the
    // lens answered: a missing lens is what this service reports (LensState NOT_CONNECTED, ServiceHealth FAILED)
    // while it reconnects, so holding readiness back would only have systemd time the start out and restart it.
    ctx.notifier.ready("driving the lens at " + config.lens.device);
    node.run(ctx.stop);
    ctx.notifier.stopping();
    log_info("lens_control: stopped");
  });
}
