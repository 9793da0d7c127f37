// frame_sink: a stand-in focus worker for testing acquisition. It reports WorkerStatus as worker K, receives the
// FocalFrames addressed to K, validates them (decode_focal_frame) and prints one line per frame; optionally saves them
// as PNG, and can die abruptly after N frames (no clean DDS shutdown: its liveliness just stops). With --health
// SERVICE it also prints that service's ServiceHealth heartbeats ("health service=... errors=... last_error=...",
// then "health_counters service=... state=... NAME=VALUE..." when it carries counters of its own),
// with --vehicle the VehicleState samples ("vehicle speed_mps=...").
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "camera/focal_frame_codec.hpp"
#include "config/deployment_file.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "io/atomic_output.hpp"
#include "program/log.hpp"
#include "program/program_main.hpp"

using namespace focusdepth;

namespace {

std::atomic<bool> g_stop{false};

struct SinkOptions {
  std::string config;
  std::uint32_t worker_id = 0;
  int status_period_ms = 250;
  std::uint32_t backlog = 0;  // reported backlog (to steer acquisition's balancing)
  std::string save_dir;
  long crash_after = 0;       // 0 = never
  std::string health_of;      // print this service's ServiceHealth
  bool vehicle = false;       // print VehicleState samples
};

const std::string kUsage =
    "usage: frame_sink --config DEPLOY.yaml --worker-id K [--status-period-ms MS] [--backlog N] [--save-dir DIR]\n"
    "                  [--crash-after N] [--health SERVICE] [--vehicle]\n";

const std::vector<OptionSpec> kOptions = {{"--config", true},  {"--worker-id", true}, {"--status-period-ms", true},
                                          {"--backlog", true}, {"--save-dir", true},  {"--crash-after", true},
                                          {"--health", true},  {"--vehicle", false}};

SinkOptions parse(const CommandLine& cl) {
  cl.expect_positional(0, "");
  SinkOptions o;
  o.config = cl.required("--config");
  cl.required("--worker-id");
  o.worker_id = static_cast<std::uint32_t>(cl.int_value("--worker-id", 0, 0));
  o.status_period_ms = cl.int_value("--status-period-ms", o.status_period_ms, 1);
  o.backlog = static_cast<std::uint32_t>(cl.int_value("--backlog", 0, 0));
  o.save_dir = cl.value_or("--save-dir", "");
  o.crash_after = cl.int_value("--crash-after", 0, 0);
  o.health_of = cl.value_or("--health", "");
  o.vehicle = cl.flag("--vehicle");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  return run_program("frame_sink", argc, argv, kUsage, kOptions, [](const CommandLine& cl) {
    const SinkOptions o = parse(cl);
    YamlSection root = load_deployment(o.config);
    YamlSection dds = root.section("dds", true);
    DdsParticipant participant(DdsSettings::from_yaml(dds), "frame_sink");
    std::atomic<std::uint64_t> processed{0}, errors{0};
    std::mutex out_mutex;
    auto frames = participant.make_reader<msg::FocalFrame>(
        [&](const msg::FocalFrame& f) {
          std::lock_guard lock(out_mutex);
          try {
            const cv::Mat image = decode_focal_frame(f);
            std::cout << "frame sweep=" << f.sweep_id() << " plane=" << f.plane_index() << " worker=" << f.worker_id()
                      << " frame_id=" << f.frame_id() << " focus_m=" << f.focus_distance_m()
                      << " power_dpt=" << f.power_dpt() << " size=" << image.cols << "x" << image.rows
                      << " mean=" << cv::mean(image)[0] << std::endl;
            if (!o.save_dir.empty()) {
              write_image_atomically(o.save_dir + "/sweep" + std::to_string(f.sweep_id()) + "_plane" +
                                         std::to_string(f.plane_index()) + ".png",
                                     image);
            }
            ++processed;
          } catch (const InputError& e) {
            ++errors;
            log_error("frame_sink: ", e.what());
          }
          if (o.crash_after > 0 && static_cast<long>(processed.load()) >= o.crash_after) {
            std::cout << "crashing" << std::endl;
            std::_Exit(3);  // like a crash: no DDS goodbye, the peers notice by liveliness and silence
          }
        },
        ReaderOptions{.worker_id = o.worker_id});
    std::unique_ptr<Reader<msg::ServiceHealth>> health;
    if (!o.health_of.empty()) {
      health = participant.make_reader<msg::ServiceHealth>([&](const msg::ServiceHealth& h) {
        if (std::string(h.service().c_str()) != o.health_of) return;
        std::lock_guard lock(out_mutex);
        std::cout << "health service=" << h.service().c_str() << " state=" << static_cast<int>(h.state())
                  << " version=" << h.version().c_str() << " received=" << h.received() << " published=" << h.published() << " errors=" << h.errors()
                  << " last_error=" << h.last_error().c_str() << std::endl;
        if (h.counters().empty()) return;
        std::cout << "health_counters service=" << h.service().c_str() << " state=" << static_cast<int>(h.state());
        for (const msg::HealthCounter& c : h.counters()) std::cout << " " << c.name().c_str() << "=" << c.value();
        std::cout << std::endl;
      });
    }
    std::unique_ptr<Reader<msg::VehicleState>> vehicle;
    if (o.vehicle) {
      vehicle = participant.make_reader<msg::VehicleState>([&](const msg::VehicleState& v) {
        std::lock_guard lock(out_mutex);
        std::cout << "vehicle speed_mps=" << v.speed_mps() << " accel_mps2=" << v.accel_mps2() << std::endl;
      });
    }
    // Announced only once its frame reader exists, so acquisition never sends to a worker that cannot receive.
    auto status = participant.make_writer<msg::WorkerStatus>();
    std::signal(SIGINT, [](int) { g_stop = true; });
    std::signal(SIGTERM, [](int) { g_stop = true; });
    log_info("frame_sink: worker ", o.worker_id, " ready");
    while (!g_stop) {
      msg::WorkerStatus s;
      s.worker_id(o.worker_id);
      s.stamp_ns(stamp_now_ns());
      s.backlog(o.backlog);
      s.processed(processed.load());
      s.errors(errors.load());
      status->publish(s);
      std::this_thread::sleep_for(std::chrono::milliseconds(o.status_period_ms));
    }
    vehicle.reset();
    health.reset();
    frames.reset();
    log_info("frame_sink: worker ", o.worker_id, " processed ", processed, ", errors ", errors);
    return 0;
  });
}
