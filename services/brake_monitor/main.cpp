// brake_monitor --config deploy/config/local.yaml
// Depth maps and vehicle state in, brake decisions out (and one line per decision on stdout). Exit 0 on
// SIGINT/SIGTERM, 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <chrono>
#include <cstdio>  // snprintf

#include "brake/stopping_model.hpp"
#include "brake/sweep_range.hpp"
#include "brake_monitor/brake_monitor_node.hpp"
#include "dds/service_main.hpp"
#include "program/log.hpp"
#include "program/version.hpp"
#include "program/watchdog_kicker.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("brake_monitor", argc, argv, {}, [](ServiceContext& ctx) {
    const BrakeMonitorConfig config = BrakeMonitorConfig::from_deployment(ctx.deployment);
    BrakeMonitorNode node(ctx.dds, config);
    const double range = protected_range_m(sweep_visible_range_m(config.plan_distances_m), config.brake);
    log_printf(
        LogLevel::info,
        "brake_monitor: ready, version %s, protected speed %.2f m/s (stopping distance within %.2f m: the sweep plan's "
        "%zu planes, max_range_m %.3g; a map's own SweepInfo takes precedence)",
        kVersion, node.protected_speed_mps(), range, config.plan_distances_m.size(), config.brake.obstacle.max_range_m);
    // Ready once its readers and writer exist (the node's constructor): a Type=notify start waits for this.
    char status[64];
    std::snprintf(status, sizeof status, "deciding, protected speed %.2f m/s", node.protected_speed_mps());
    ctx.notifier.ready(status);
    WatchdogKicker watchdog(ctx.notifier);  // WatchdogSec=: kicked by the deadline-check loop itself (spin)
    // A loop slower than half the interval kicks late: systemd would restart a healthy service.
    if (watchdog.period() && std::chrono::duration<double>(*watchdog.period()).count() < config.check_period_s)
      log_printf(LogLevel::warn, "brake_monitor: warning: check_period_s %.3g s exceeds half of WatchdogSec",
                 config.check_period_s);
    node.spin(ctx.stop, watchdog);
    ctx.notifier.stopping();
  });
}
