// focusdepth depth-maps: listens to depth_fit's DepthMap topic, prints one line per map and can save each as a
// float TIFF — the output end of a live pipeline (acquisition → focus_measure → depth_fit) for scripts and tests.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <focusdepth.h>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "config/config_error.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "io/float_tiff.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth depth-maps [--config DEPLOYMENT.yaml] [--save DIR] [--maps N] [--timeout S]\n"
    "Prints a line per DepthMap depth_fit publishes: sweep, frames used/expected, complete, coverage, the fraction\n"
    "beyond the sweep (+inf), latency; with --save also writes DIR/depth_<sweep id>.tiff (float metres, NaN unknown,\n"
    "+inf beyond the sweep). Ends after N maps (exit 0),\n"
    "after S seconds without them all (exit 1), or on SIGINT/SIGTERM (exit 0).\n";

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--config", true}, {"--save", true}, {"--maps", true}, {"--timeout", true}});
  cl.expect_positional(0, "");
  const std::optional<std::string> save = cl.value("--save");
  const int target = cl.int_value("--maps", 0, 0, 1'000'000);
  const double timeout_s = cl.double_value("--timeout", 0, 0, 1e6);  // 0: none
  DdsParticipant participant(command_dds_settings(cl.value("--config")), "depth_maps");
  std::mutex mutex;
  std::condition_variable cv;
  int received = 0;
  auto reader = participant.make_reader<msg::DepthMap>([&](const msg::DepthMap& m) {
    std::string saved;
    if (save && m.width() > 0 && m.depth().size() == static_cast<std::size_t>(m.width()) * m.height()) {
      const cv::Mat depth(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                          const_cast<float*>(m.depth().data()));
      try {
        saved = *save + "/depth_" + std::to_string(m.sweep_id()) + ".tiff";
        write_float_tiff(saved, depth);
      } catch (const InputError& e) {
        log_printf(LogLevel::error, "focusdepth depth-maps: %s", e.what());  // a listener must not throw into DDS
        saved.clear();
      }
    }
    std::lock_guard lock(mutex);
    std::size_t beyond = 0;  // +inf: beyond the sweep
    for (float d : m.depth()) beyond += std::isinf(d) && d > 0 ? 1 : 0;
    std::printf("map sweep=%u frames=%u/%u complete=%d coverage=%.3f beyond=%.3f latency_s=%.3f method=%s%s%s\n",
                m.sweep_id(), m.frames_used(), m.frames_expected(), m.complete() ? 1 : 0, m.coverage(),
                m.depth().empty() ? 0.0 : static_cast<double>(beyond) / static_cast<double>(m.depth().size()),
                m.latency_s(),
                m.method().size() == 0 ? "?" : m.method().c_str(), saved.empty() ? "" : " saved=", saved.c_str());
    std::fflush(stdout);
    ++received;
    cv.notify_all();
  });
  stop_on_signals();
  log_printf(LogLevel::info, "focusdepth depth-maps: listening");
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::unique_lock lock(mutex);
  while (!stop_requested() && (target == 0 || received < target)) {
    cv.wait_for(lock, std::chrono::milliseconds(50));
    if (timeout_s > 0 && std::chrono::steady_clock::now() >= until) {
      log_printf(LogLevel::error, "focusdepth depth-maps: %d of %d maps within %.1f s", received, target, timeout_s);
      return 1;
    }
  }
  return 0;
}

const RegisterCommand kRegister{{"depth-maps", "print (and save) the DepthMaps a live pipeline publishes", kUsage, run}};

}  // namespace
}  // namespace focusdepth
