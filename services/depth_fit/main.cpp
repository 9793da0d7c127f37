// depth_fit --config deploy/config/local.yaml [--png-dir DIR]
// Sweeps of focus measures in, depth maps out. Exit 0 on SIGINT/SIGTERM, 2 on a bad command line or
// configuration, 1 when DDS cannot start.
#include <string>

#include "depth_fit/depth_fit_node.hpp"
#include "dds/service_main.hpp"
#include "program/log.hpp"
#include "program/version.hpp"
#include "program/watchdog_kicker.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("depth_fit", argc, argv, {{"--png-dir", "DIR"}}, [](ServiceContext& ctx) {
    // With the optics acquisition computed the sweeps' focus distances with (defaults when the block is absent, as
    // there), and the plan's plane count.
    DepthFitConfig config = DepthFitConfig::from_deployment(ctx.deployment);
    if (const auto dir = ctx.args.value("--png-dir")) config.png_dir = *dir;  // e.g. the demo's out/
    DepthFitNode node(ctx.dds, config);
    const std::string method = config.method ? depth_method_name(*config.method) : "auto";
    log_info("depth_fit: ready (method ", method, "), version ", kVersion);
    // Ready once its readers, writer and fold thread exist (the node's constructor): a Type=notify start waits.
    ctx.notifier.ready("fitting depth, method " + method);
    WatchdogKicker watchdog(ctx.notifier);  // WatchdogSec=: kicked by the timeout/PNG loop itself (spin)
    node.spin(ctx.stop, watchdog);
    ctx.notifier.stopping();
  });
}
