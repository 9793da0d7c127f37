// focus_measure --config deploy/config/local.yaml --worker-id K
// One focus worker: the frames addressed to worker K in, their focus measures out. Exit 0 on SIGINT/SIGTERM,
// 2 on a bad command line or configuration, 1 when DDS cannot start.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "config/deployment_file.hpp"
#include "focus_measure_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace focusdepth;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string config_path;
  long worker_id = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--config") config_path = argv[i + 1];
    else if (key == "--worker-id") worker_id = std::strtol(argv[i + 1], nullptr, 10);
    else worker_id = -2;
  }
  if (config_path.empty() || worker_id < 0 || argc % 2 == 0) {
    std::fprintf(stderr, "usage: focus_measure --config FILE --worker-id K (K >= 0)\n");
    return 2;
  }
  try {
    YamlSection root = load_deployment(config_path);
    YamlSection dds_section = root.section("dds", true);
    YamlSection focus_section = root.section("focus");
    YamlSection own_section = root.section("focus_measure", true);
    const DdsSettings dds = DdsSettings::from_yaml(dds_section);
    const FocusMeasureParams focus = FocusMeasureParams::from_yaml(focus_section);
    const FocusWorkerConfig config = FocusWorkerConfig::from_yaml(own_section);
    FocusMeasureNode node(dds, static_cast<std::uint32_t>(worker_id), config, focus);
    std::fprintf(stderr, "focus_measure %ld: ready\n", worker_id);
    node.spin(g_stop);
  } catch (const InputError& e) {
    std::fprintf(stderr, "focus_measure: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "focus_measure: %s\n", e.what());
    return 1;
  }
  return 0;
}
