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
#include "program/standard_options.hpp"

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

long to_long(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    const long n = std::stol(v, &used);
    if (used == v.size() && n >= 0) return n;
  } catch (const std::exception&) {
  }
  throw InputError("frame_sink: " + option + " needs a non-negative integer, got '" + v + "'");
}

const std::string kUsage =
    "usage: frame_sink --config DEPLOY.yaml --worker-id K [--status-period-ms MS] [--backlog N] [--save-dir DIR]\n"
    "                  [--crash-after N] [--health SERVICE] [--vehicle]\n";

SinkOptions parse(int argc, char** argv) {
  SinkOptions o;
  bool have_id = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vehicle") {
      o.vehicle = true;
      continue;
    }
    if (i + 1 >= argc) throw InputError("frame_sink: " + a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--config") {
      o.config = v;
    } else if (a == "--worker-id") {
      o.worker_id = static_cast<std::uint32_t>(to_long(a, v));
      have_id = true;
    } else if (a == "--status-period-ms") {
      o.status_period_ms = static_cast<int>(std::max(1L, to_long(a, v)));
    } else if (a == "--backlog") {
      o.backlog = static_cast<std::uint32_t>(to_long(a, v));
    } else if (a == "--save-dir") {
      o.save_dir = v;
    } else if (a == "--crash-after") {
      o.crash_after = to_long(a, v);
    } else if (a == "--health") {
      o.health_of = v;
    } else {
      throw InputError("frame_sink: unknown option '" + a + "'\n" + kUsage);
    }
  }
  if (o.config.empty() || !have_id) throw InputError("frame_sink: --config and --worker-id are required");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = answer_standard_option("frame_sink", argc, argv, kUsage)) return *code;
  try {
    const SinkOptions o = parse(argc, argv);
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
            std::cerr << "frame_sink: " << e.what() << std::endl;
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
    std::cerr << "frame_sink: worker " << o.worker_id << " ready" << std::endl;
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
    std::cerr << "frame_sink: worker " << o.worker_id << " processed " << processed << ", errors " << errors
              << std::endl;
    return 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "frame_sink: " << e.what() << std::endl;
    return 1;
  }
}
