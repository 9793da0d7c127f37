// focus_measure --config deploy/config/local.yaml --worker-id K
// One focus worker: the frames addressed to worker K in, their focus measures out. Exit 0 on SIGINT/SIGTERM,
// 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <cstdint>
#include <string>

#include "dds/service_main.hpp"
#include "program/log.hpp"
#include "program/version.hpp"
#include "focus_measure/focus_measure_node.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("focus_measure", argc, argv, {{"--worker-id", "K", true}}, [](ServiceContext& ctx) {
    const int worker_id = ctx.args.int_value("--worker-id", 0, 0, 0xFFFF);
    const FocusSetup focus = FocusSetup::from_deployment(ctx.deployment);
    YamlSection own_section = ctx.deployment.section("focus_measure", true);
    const FocusWorkerConfig config = FocusWorkerConfig::from_yaml(own_section);
    FocusMeasureNode node(ctx.dds, static_cast<std::uint32_t>(worker_id), config, focus.params);
    log_info("focus_measure ", worker_id, ": ready", focus.why.empty() ? "" : "; ", focus.why, ", version ", kVersion);
    // Ready once its reader, writer and operator exist (the node's constructor): a Type=notify start waits.
    ctx.notifier.ready("measuring focus, worker " + std::to_string(worker_id));
    node.spin(ctx.stop);
    ctx.notifier.stopping();
  });
}
