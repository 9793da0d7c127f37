// acquisition: acquisition --config DEPLOYMENT.yaml [--sweeps N]. Exit 0 when done or stopped (SIGINT/SIGTERM),
// 1 when a sweep failed (aborted by a lens or camera fault), 2 on a bad deployment or a camera that cannot be opened.
#include <atomic>
#include <climits>
#include <csignal>
#include <string>

#include "acquisition/acquisition_node.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"
#include "program/service_notifier.hpp"
#include "program/version.hpp"

namespace {
std::atomic<bool> g_stop{false};
}

int main(int argc, char** argv) {
  using namespace focusdepth;
  const char* usage = "usage: acquisition --config DEPLOYMENT.yaml [--sweeps N]\n";
  return run_program(
      "acquisition", argc, argv, usage, {{"--config", true}, {"--sweeps", true}}, [](const CommandLine& args) {
        args.expect_positional(0, "");
        const std::string config_path = args.required("--config");
        const int sweeps = args.int_value("--sweeps", -1, 0, INT_MAX);  // checked before the deployment is read
        AcquisitionConfig config = AcquisitionConfig::load(config_path);
        if (args.value("--sweeps")) config.params.sweeps = sweeps;
        std::signal(SIGINT, [](int) { g_stop = true; });
        std::signal(SIGTERM, [](int) { g_stop = true; });
        ServiceNotifier notifier = ServiceNotifier::from_environment("acquisition");
        AcquisitionNode node(config);
        log_info("acquisition: running, ", config.plan.planes.size(), " planes a sweep, version ", kVersion);
        // Ready once the camera is open and the DDS side exists (the node's constructor): a Type=notify start waits.
        notifier.ready("sweeping, " + std::to_string(config.plan.planes.size()) + " planes a sweep");
        const int code = node.run(g_stop);
        notifier.stopping();
        return code;
      });
}
