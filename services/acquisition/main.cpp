// acquisition: acquisition --config DEPLOYMENT.yaml [--sweeps N]. Exit 0 when done or stopped (SIGINT/SIGTERM),
// 1 when a sweep failed (aborted by a lens or camera fault), 2 on a bad deployment or a camera that cannot be opened.
#include <atomic>
#include <csignal>
#include <iostream>
#include <string>

#include "acquisition/acquisition_node.hpp"
#include "program/service_notifier.hpp"
#include "program/standard_options.hpp"
#include "program/version.hpp"

namespace {
std::atomic<bool> g_stop{false};
}

int main(int argc, char** argv) {
  using namespace focusdepth;
  const char* usage = "usage: acquisition --config DEPLOYMENT.yaml [--sweeps N]\n";
  if (const auto code = answer_standard_option("acquisition", argc, argv, usage)) return *code;
  std::string config_path, sweeps;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if ((key != "--config" && key != "--sweeps") || i + 1 >= argc) {
      std::cerr << "acquisition: bad option " << key << "\n" << usage;
      return 2;
    }
    (key == "--config" ? config_path : sweeps) = argv[++i];
  }
  if (config_path.empty()) {
    std::cerr << usage;
    return 2;
  }
  try {
    AcquisitionConfig config = AcquisitionConfig::load(config_path);
    if (!sweeps.empty()) {
      std::size_t used = 0;
      config.params.sweeps = std::stoi(sweeps, &used);
      if (used != sweeps.size() || config.params.sweeps < 0) throw InputError("acquisition: --sweeps needs N >= 0");
    }
    std::signal(SIGINT, [](int) { g_stop = true; });
    std::signal(SIGTERM, [](int) { g_stop = true; });
    ServiceNotifier notifier = ServiceNotifier::from_environment("acquisition");
    AcquisitionNode node(config);
    std::cerr << "acquisition: running, " << config.plan.planes.size() << " planes a sweep, version " << kVersion
              << std::endl;
    // Ready once the camera is open and the DDS side exists (the node's constructor): a Type=notify start waits.
    notifier.ready("sweeping, " + std::to_string(config.plan.planes.size()) + " planes a sweep");
    const int code = node.run(g_stop);
    notifier.stopping();
    return code;
  } catch (const Error& e) {  // bad input 2, a device fault (no camera, the lens) 3
    std::cerr << "acquisition: " << e.what() << "\n";
    return e.exit_status();
  } catch (const std::exception& e) {
    std::cerr << "acquisition: " << e.what() << "\n";
    return 1;
  }
}
