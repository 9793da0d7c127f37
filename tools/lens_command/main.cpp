// lens_command: sends one LensCommand to lens_control and prints the LensState that answers it, or waits for
// lens_control's ServiceHealth. For integrators checking a lens and for the integration tests.
//   lens_command --config DEPLOYMENT.yaml --power DPT [--sweep N] [--plane N] [--count N] [--timeout S]
//   lens_command --config DEPLOYMENT.yaml --health [--timeout S]   (the first heartbeat after the call)
// Exit: 0 answered LENS_OK (or health received), 1 answered with an error status, 2 bad arguments/config,
// 3 no answer within the timeout.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include "config/deployment_file.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"

namespace {

using namespace focusdepth;

const char* status_name(msg::LensStatus s) {
  switch (s) {
    case msg::LENS_OK: return "LENS_OK";
    case msg::LENS_TIMEOUT: return "LENS_TIMEOUT";
    case msg::LENS_BAD_REPLY: return "LENS_BAD_REPLY";
    case msg::LENS_OUT_OF_RANGE: return "LENS_OUT_OF_RANGE";
    case msg::LENS_TEMPERATURE: return "LENS_TEMPERATURE";
    case msg::LENS_NOT_CONNECTED: return "LENS_NOT_CONNECTED";
    case msg::LENS_DEVICE_ERROR: return "LENS_DEVICE_ERROR";
  }
  return "?";
}

const char* health_name(msg::HealthState s) {
  switch (s) {
    case msg::HEALTH_STARTING: return "STARTING";
    case msg::HEALTH_OK: return "OK";
    case msg::HEALTH_DEGRADED: return "DEGRADED";
    case msg::HEALTH_FAILED: return "FAILED";
    case msg::HEALTH_STOPPING: return "STOPPING";
  }
  return "?";
}

const char* kUsage =
    "usage: lens_command --config DEPLOYMENT.yaml --power DPT [--sweep N] [--plane N] [--count N] [--timeout S]\n"
    "       lens_command --config DEPLOYMENT.yaml --health [--timeout S]\n"
    "Sends LensCommands to lens_control and prints the LensState answering each, or its next ServiceHealth.\n"
    "Exit 0 answered LENS_OK (or health received), 1 an error status, 2 bad arguments, 3 no answer in time.\n";

struct Args {
  std::string config;
  std::optional<double> power;
  bool health = false;
  std::uint32_t sweep = 0, plane = 0;
  int count = 1;  // commands in a row (planes plane, plane+1, ...), like one sweep at one focal power
  double timeout_s = 10;
};

const std::vector<OptionSpec> kOptions = {{"--config", true}, {"--power", true}, {"--health", false}, {"--sweep", true},
                                          {"--plane", true},  {"--count", true}, {"--timeout", true}};

Args parse(const CommandLine& cl) {
  cl.expect_positional(0, "");
  Args a;
  a.config = cl.required("--config");
  a.health = cl.flag("--health");
  if (cl.value("--power")) a.power = cl.double_value("--power", 0);
  a.sweep = static_cast<std::uint32_t>(cl.int_value("--sweep", 0, 0));
  a.plane = static_cast<std::uint32_t>(cl.int_value("--plane", 0, 0));
  a.count = cl.int_value("--count", a.count, 1, 100000);
  a.timeout_s = cl.double_value("--timeout", a.timeout_s, 0.001, 86400);
  if (a.health == a.power.has_value()) throw UsageError("give exactly one of --power DPT or --health");
  return a;
}

int exchange(const Args& args, const DdsSettings& dds) {
  const auto timeout = std::chrono::milliseconds(static_cast<long>(args.timeout_s * 1000));
  // What this throws (e.g. a DDS Security file or grant that cannot be used) is run_program's to report.
  DdsParticipant participant(dds, "lens_command");
  std::mutex mutex;
  std::condition_variable cv;
  if (args.health) {
    std::optional<msg::ServiceHealth> got;
    // ServiceHealth is transient-local: the first sample may be the last heartbeat from before we asked.
    const std::uint64_t asked_ns = stamp_now_ns();
    auto reader = participant.make_reader<msg::ServiceHealth>([&](const msg::ServiceHealth& h) {
      if (h.service() != "lens_control" || h.stamp_ns() < asked_ns) return;
      std::lock_guard lock(mutex);
      got = h;
      cv.notify_all();
    });
    std::unique_lock lock(mutex);
    if (!cv.wait_for(lock, timeout, [&] { return got.has_value(); })) {
      log_error("lens_command: no ServiceHealth from lens_control within ", args.timeout_s, " s");
      return 3;
    }
    std::cout << "state=" << health_name(got->state()) << " version=" << got->version()
              << " received=" << got->received() << " published=" << got->published() << " errors=" << got->errors()
              << " temperature_c=" << got->temperature_c() << " last_error=\"" << got->last_error() << "\""
              << std::endl;
    return 0;
  }
  std::optional<msg::LensState> answer;
  std::uint32_t waiting_for = args.plane;
  auto reader = participant.make_reader<msg::LensState>([&](const msg::LensState& s) {
    std::lock_guard lock(mutex);
    if (s.sweep_id() != args.sweep || s.plane_index() != waiting_for) return;
    answer = s;
    cv.notify_all();
  });
  auto writer = participant.make_writer<msg::LensCommand>();
  if (!writer->wait_for_matched(1, timeout) || !reader->wait_for_matched(1, timeout)) {
    log_error("lens_command: no lens_control found within ", args.timeout_s, " s");
    return 3;
  }
  int status = 0;
  for (int i = 0; i < args.count; ++i) {
    msg::LensCommand c;
    c.stamp_ns(stamp_now_ns());
    c.sweep_id(args.sweep);
    c.plane_index(args.plane + static_cast<std::uint32_t>(i));
    c.target_power_dpt(*args.power);
    {
      std::lock_guard lock(mutex);
      answer.reset();
      waiting_for = c.plane_index();
    }
    const auto sent = std::chrono::steady_clock::now();
    if (!writer->publish(c)) {
      log_error("lens_command: ", writer->last_error());
      return 1;
    }
    std::unique_lock lock(mutex);
    if (!cv.wait_for(lock, timeout, [&] { return answer.has_value(); })) {
      log_error("lens_command: no LensState for sweep ", args.sweep, " plane ", c.plane_index(), " within ",
                args.timeout_s, " s");
      return 3;
    }
    std::cout << "status=" << status_name(answer->status()) << " target_dpt=" << answer->target_power_dpt()
              << " applied_dpt=" << answer->applied_power_dpt() << " settled=" << answer->settled()
              << " settle_time_s=" << answer->settle_time_s() << " roundtrip_ms="
              << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count()
              << " message=\"" << answer->message() << "\"" << std::endl;
    if (answer->status() != msg::LENS_OK) status = 1;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return run_program("lens_command", argc, argv, kUsage, kOptions, [](const CommandLine& cl) {
    const Args args = parse(cl);
    YamlSection root = load_deployment(args.config);
    YamlSection section = root.section("dds", true);
    return exchange(args, DdsSettings::from_yaml(section));
  });
}
