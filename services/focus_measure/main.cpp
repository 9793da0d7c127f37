// focus_measure --config deploy/config/local.yaml --worker-id K
// One focus worker: the frames addressed to worker K in, their focus measures out. Exit 0 on SIGINT/SIGTERM,
// 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <cstdint>
#include <cstdio>
#include <string>

#include "config/config_error.hpp"
#include "dds/service_main.hpp"
#include "program/version.hpp"
#include "focus_measure/focus_measure_node.hpp"

int main(int argc, char** argv) {
  using namespace focusdepth;
  return run_service("focus_measure", argc, argv, {{"--worker-id", "K", true}}, [](ServiceContext& ctx) {
    const std::string id_text = ctx.options.at("--worker-id");
    std::size_t used = 0;
    long worker_id = -1;
    try {
      worker_id = std::stol(id_text, &used);
    } catch (const std::exception&) {
    }
    if (used != id_text.size() || worker_id < 0 || worker_id > 0xFFFF)
      throw InputError("--worker-id: expected an integer 0..65535, got '" + id_text + "'");
    const FocusSetup focus = FocusSetup::from_deployment(ctx.deployment);
    YamlSection own_section = ctx.deployment.section("focus_measure", true);
    const FocusWorkerConfig config = FocusWorkerConfig::from_yaml(own_section);
    FocusMeasureNode node(ctx.dds, static_cast<std::uint32_t>(worker_id), config, focus.params);
    std::fprintf(stderr, "focus_measure %ld: ready%s%s, version %s\n", worker_id, focus.why.empty() ? "" : "; ",
                 focus.why.c_str(), kVersion);
    // Ready once its reader, writer and operator exist (the node's constructor): a Type=notify start waits.
    ctx.notifier.ready("measuring focus, worker " + std::to_string(worker_id));
    node.spin(ctx.stop);
    ctx.notifier.stopping();
  });
}
