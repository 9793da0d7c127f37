// focusdepth replay SWEEP.yaml... : recorded sweeps published from memory in place of acquisition (SweepInfo, then
// FocalFrame addressed to the focus workers), and the DepthMaps that come back timed and counted.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <focusdepth.h>

#include "camera/focal_frame_codec.hpp"
#include "command.hpp"
#include "program/command_line.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "dds_cmd_replay_mcap.hpp"
#include "dds_command_settings.hpp"
#include "io/float_tiff.hpp"
#include "io/frame_io.hpp"
#include "io/sweep_manifest.hpp"
#include "optics/two_lens_optics.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"

namespace focusdepth {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// SIGINT/SIGTERM: stop sending, report what came back, exit cleanly (so DDS releases its shared memory).

const char* const kUsage =
    "usage: focusdepth replay SWEEP.yaml... [options]\n"
    "Publishes the sweeps (loaded into memory first) as acquisition would: a SweepInfo, then each frame as a\n"
    "FocalFrame addressed to a focus worker (the least loaded; at most --window frames in flight per worker, from\n"
    "their WorkerStatus). Several SWEEP.yaml files are replayed in turn. Then waits for the DepthMaps and reports\n"
    "frames/s, frames lost and the latency from the last frame of a sweep to its DepthMap.\n\n"
    "options:\n"
    "  --config FILE        deployment file whose dds: section to use (default: deploy/dds/local.xml or the env)\n"
    "  --workers K          focus workers 0..K-1 to address (default 1)\n"
    "  --sweeps N           sweeps to publish (default: one per SWEEP.yaml)\n"
    "  --rate FPS           frames per second (default 0 = as fast as the workers take them)\n"
    "  --original-rate      pace the frames as they were taken: the spacing of the manifest's stamp_ns (a\n"
    "                       `focusdepth record` recording), within a sweep and between consecutive sweeps; where the\n"
    "                       next sweep does not follow the last in time (the list wraps around, or mixes recordings)\n"
    "                       the gap is the last sweep's median frame spacing\n"
    "  --window N           frames in flight per worker (default 4)\n"
    "  --first-sweep-id ID  id of the first sweep (default 1)\n"
    "  --discovery-timeout S  wait this long for the workers and depth_fit (default 10)\n"
    "  --worker-timeout S   a worker whose frames are not done this long is dropped (default 2)\n"
    "  --wait S             after the last frame, wait this long for the DepthMaps (default 5)\n"
    "  --vehicle-speed V    also publish VehicleState at 20 Hz with this speed (m/s), standing in for the vehicle\n"
    "  --frame-age S        stamp each frame S seconds before it is sent, as frames that reach the host late\n"
    "  --save-depth DIR     write each DepthMap received as DIR/depth_<sweep id>.tiff (float metres, NaN unknown)\n"
    "  --print-maps         one line per DepthMap received\n"
    "  --require-complete   exit 1 unless every sweep came back as a complete DepthMap\n"
    "\nfocusdepth replay --mcap FILE [--config FILE] [--readers N] [--sweep-readers N] [--discovery-timeout S]\n"
    "[--wait S]: a record --mcap file's SweepInfos and FocalFrames, byte for byte at their recorded spacing, once N\n"
    "FocalFrame and N SweepInfo readers (default 1 each) matched (dds_cmd_replay_mcap.cpp)\n";

// One recorded sweep, ready to publish: the plan and every frame's sample (pixels included).
struct ReplaySweep {
  std::string path;
  msg::SweepInfo info;
  std::vector<msg::FocalFrame> frames;
  std::vector<std::int64_t> stamps_ns;  // when each frame was taken (manifest stamp_ns); empty when not recorded
};

constexpr std::size_t kMaxPlanes = 256;  // SweepInfo's bound

ReplaySweep load_replay_sweep(const std::string& path) {
  const SweepManifest m = SweepManifest::load(path);
  if (m.frames.size() > kMaxPlanes) {
    throw InputError(path + ": " + std::to_string(m.frames.size()) + " frames, more than a SweepInfo carries (" +
                     std::to_string(kMaxPlanes) + ")");
  }
  std::optional<TwoLensOptics> optics;
  if (m.optics) optics.emplace(*m.optics);
  const std::vector<double> distances = m.distances_m();
  ReplaySweep s;
  s.path = path;
  s.stamps_ns = m.stamps_ns();
  FrameSizeCheck sizes;
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    const cv::Mat image = load_frame_gray(m.frame_path(i));
    sizes.check(image, m.frame_label(i));
    msg::FocalFrame f;
    f.plane_index(static_cast<std::uint32_t>(i + 1));
    f.frame_id(i + 1);
    const double d = distances.empty() ? std::nan("") : distances[i];
    f.focus_distance_m(d);
    f.power_dpt(optics && !distances.empty() ? optics->focal_power_dpt(d) : std::nan(""));
    f.exposure_us(std::nan(""));
    set_focal_frame_pixels(f, image);
    s.frames.push_back(std::move(f));
  }
  s.info.plane_count(static_cast<std::uint32_t>(m.frames.size()));
  s.info.plan_kind(msg::PLAN_EXPLICIT);
  s.info.subsampled(false);
  s.info.distance_m(distances);
  if (optics && !distances.empty()) {
    for (double d : distances) s.info.power_dpt().push_back(optics->focal_power_dpt(d));
  }
  s.info.width(s.frames.front().width());
  s.info.height(s.frames.front().height());
  return s;
}

// --original-rate: seconds from each frame to the next, in publishing order (sweep n of `sweeps` is
// recorded[n % size]). Within a sweep, the recorded spacing; between sweeps, the recorded gap when the next sweep was
// taken after the last (one recording, in order), else the last sweep's median spacing. Throws InputError naming a
// sweep without stamps.
std::vector<double> original_intervals_s(const std::vector<ReplaySweep>& recorded, int sweeps) {
  for (const ReplaySweep& r : recorded) {
    if (r.stamps_ns.size() != r.frames.size()) {
      throw InputError(r.path + ": no stamp_ns for its frames, so no original rate (record it with `focusdepth "
                       "record`, or use --rate)");
    }
  }
  std::vector<double> out;
  const auto seconds = [](std::int64_t from, std::int64_t to) { return static_cast<double>(to - from) * 1e-9; };
  for (int n = 0; n < sweeps; ++n) {
    const ReplaySweep& s = recorded[static_cast<std::size_t>(n) % recorded.size()];
    std::vector<double> spacing;
    for (std::size_t i = 1; i < s.stamps_ns.size(); ++i) spacing.push_back(seconds(s.stamps_ns[i - 1], s.stamps_ns[i]));
    out.insert(out.end(), spacing.begin(), spacing.end());
    if (n + 1 == sweeps) break;
    const ReplaySweep& next = recorded[static_cast<std::size_t>(n + 1) % recorded.size()];
    const std::int64_t gap_ns = next.stamps_ns.front() - s.stamps_ns.back();
    if (gap_ns > 0) {
      out.push_back(gap_ns * 1e-9);
    } else {
      std::nth_element(spacing.begin(), spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2), spacing.end());
      out.push_back(spacing[spacing.size() / 2]);
    }
  }
  return out;
}

// Frames in flight per worker: sent minus done (processed + rejected) as its WorkerStatus reports. The counters in
// WorkerStatus are the worker's lifetime totals, so the first report of each worker is the baseline.
class WorkerWindow {
 public:
  WorkerWindow(int workers, int window) : window_(window), workers_(static_cast<std::size_t>(workers)) {}

  void on_status(const msg::WorkerStatus& s) {
    std::lock_guard lock(mutex_);
    if (s.worker_id() >= workers_.size()) return;
    Worker& w = workers_[s.worker_id()];
    const std::uint64_t done = s.processed() + s.errors();
    if (!w.base) w.base = done;
    if (done - *w.base > w.done) {
      w.done = done - *w.base;
      w.progress_at = Clock::now();
    }
    cv_.notify_all();
  }

  // True once every worker has reported (so it is running and its baseline is known).
  bool wait_all_reported(Clock::time_point until) {
    std::unique_lock lock(mutex_);
    return cv_.wait_until(lock, until, [&] {
      return std::all_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.base.has_value(); });
    });
  }

  // The least loaded live worker with room in its window (ties: round robin), waiting for room. A worker whose
  // frames have not progressed for `worker_timeout` is dropped. nullopt when no worker is left, or on a signal.
  std::optional<std::uint32_t> acquire(Clock::duration worker_timeout) {
    std::unique_lock lock(mutex_);
    while (!stop_requested()) {
      const Clock::time_point now = Clock::now();
      std::optional<std::uint32_t> best;
      std::uint64_t best_load = 0;
      for (std::size_t k = 0; k < workers_.size(); ++k) {
        const std::size_t i = (next_ + k) % workers_.size();
        Worker& w = workers_[i];
        if (w.dropped) continue;
        const std::uint64_t load = w.sent - w.done;
        if (load > 0 && now - w.progress_at > worker_timeout) {
          w.dropped = true;
          log_printf(LogLevel::warn, "focusdepth replay: worker %zu dropped: %llu frames not done for %.1f s", i,
                     static_cast<unsigned long long>(load), std::chrono::duration<double>(worker_timeout).count());
          continue;
        }
        if (load < static_cast<std::uint64_t>(window_) && (!best || load < best_load)) {
          best = static_cast<std::uint32_t>(i);
          best_load = load;
        }
      }
      if (best) {
        Worker& w = workers_[*best];
        if (w.sent == w.done) w.progress_at = now;  // an idle worker's clock starts with its next frame
        ++w.sent;
        next_ = (*best + 1) % workers_.size();
        return best;
      }
      if (std::all_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.dropped; })) return std::nullopt;
      cv_.wait_for(lock, milliseconds(20));
    }
    return std::nullopt;
  }

  // One line per worker: frames sent to it, frames it reported done, and whether it was dropped.
  void print_workers() const {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      const Worker& w = workers_[i];
      std::printf("replay: worker %zu: %llu frames sent, %llu done%s\n", i, static_cast<unsigned long long>(w.sent),
                  static_cast<unsigned long long>(w.done), w.dropped ? ", dropped" : "");
    }
  }

  std::uint64_t lost() const {  // frames sent to workers that were dropped and never done
    std::lock_guard lock(mutex_);
    std::uint64_t n = 0;
    for (const Worker& w : workers_) {
      if (w.dropped) n += w.sent - w.done;
    }
    return n;
  }

 private:
  struct Worker {
    std::optional<std::uint64_t> base;
    std::uint64_t sent = 0, done = 0;
    Clock::time_point progress_at = Clock::now();
    bool dropped = false;
  };
  const int window_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Worker> workers_;
  std::size_t next_ = 0;
};

// What came back for one sweep.
struct SweepOutcome {
  std::uint64_t first_frame_ns = 0, last_frame_ns = 0;  // publish stamps
  std::uint32_t frames_sent = 0, frames_expected = 0;
  bool map_received = false, complete = false;
  std::uint32_t frames_used = 0;
  double last_frame_to_map_s = 0, first_frame_to_map_s = 0;
  std::uint64_t map_received_ns = 0;
};

std::string format_ms(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f ms", seconds * 1e3);
  return text;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

// --rate as the result line gives it: "751", "12.5".
std::string format_rate(double rate) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", rate);
  return text;
}

int run(const std::vector<std::string>& args) {
  if (std::find(args.begin(), args.end(), "--mcap") != args.end()) return run_replay_mcap(args);  // a recording
  const CommandLine cl(args, {{"--config", true}, {"--workers", true}, {"--sweeps", true}, {"--rate", true},
                              {"--window", true}, {"--first-sweep-id", true}, {"--discovery-timeout", true},
                              {"--worker-timeout", true}, {"--wait", true}, {"--print-maps", false},
                              {"--vehicle-speed", true}, {"--save-depth", true},
                              {"--require-complete", false}, {"--original-rate", false}, {"--frame-age", true}});
  if (cl.positional().empty()) throw UsageError("missing argument: SWEEP.yaml");
  const int workers = cl.int_value("--workers", 1, 1, 1024);
  const int sweeps = cl.int_value("--sweeps", static_cast<int>(cl.positional().size()), 1, 1'000'000);
  const double rate = cl.double_value("--rate", 0.0, 0.0, 1e6);
  const bool original_rate = cl.flag("--original-rate");
  if (original_rate && cl.value("--rate")) throw UsageError("--rate and --original-rate exclude each other");
  const int window = cl.int_value("--window", 4, 1, 64);
  const auto first_id = static_cast<std::uint32_t>(cl.uint64_value("--first-sweep-id", 1));
  const double discovery_s = cl.double_value("--discovery-timeout", 10.0, 0.0, 600.0);
  const auto worker_timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(cl.double_value("--worker-timeout", 2.0, 0.05, 600.0)));
  const double wait_s = cl.double_value("--wait", 5.0, 0.0, 600.0);
  const bool print_maps = cl.flag("--print-maps");
  const auto frame_age_ns = static_cast<std::uint64_t>(cl.double_value("--frame-age", 0.0, 0.0, 3600.0) * 1e9);
  const std::optional<std::string> save_depth = cl.value("--save-depth");
  stop_on_signals();
  std::optional<double> vehicle_speed;
  if (cl.value("--vehicle-speed")) vehicle_speed = cl.double_value("--vehicle-speed", 0.0, -100.0, 100.0);

  std::vector<ReplaySweep> recorded;
  for (const std::string& path : cl.positional()) recorded.push_back(load_replay_sweep(path));
  std::size_t total_frames = 0;
  for (int n = 0; n < sweeps; ++n) total_frames += recorded[static_cast<std::size_t>(n) % recorded.size()].frames.size();
  // --original-rate: frame k goes out at start + offsets_s[k] (the recorded spacing, summed).
  std::vector<double> offsets_s;
  if (original_rate) {
    offsets_s.push_back(0.0);
    for (double dt : original_intervals_s(recorded, sweeps)) offsets_s.push_back(offsets_s.back() + dt);
    std::printf("replay: original rate: %zu frames over %.3f s as recorded (%.1f frames/s)\n", offsets_s.size(),
                offsets_s.back(), offsets_s.back() > 0 ? static_cast<double>(offsets_s.size() - 1) / offsets_s.back() : 0.0);
    std::fflush(stdout);
  }

  DdsParticipant participant(command_dds_settings(cl.value("--config")), "replay");
  auto info_writer = participant.make_writer<msg::SweepInfo>();
  auto frame_writer = participant.make_writer<msg::FocalFrame>();
  WorkerWindow balance(workers, window);
  std::mutex outcome_mutex;
  std::condition_variable outcome_cv;
  std::map<std::uint32_t, SweepOutcome> outcomes;
  std::size_t maps_received = 0;
  auto status_reader =
      participant.make_reader<msg::WorkerStatus>([&](const msg::WorkerStatus& s) { balance.on_status(s); });
  auto map_reader = participant.make_reader<msg::DepthMap>([&](const msg::DepthMap& m) {
    const std::uint64_t now = stamp_now_ns();
    std::lock_guard lock(outcome_mutex);
    auto it = outcomes.find(m.sweep_id());
    if (it == outcomes.end() || it->second.map_received) return;  // not ours (another source), or a repeat
    SweepOutcome& o = it->second;
    o.map_received = true;
    o.map_received_ns = now;
    o.complete = m.complete();
    o.frames_used = m.frames_used();
    if (o.frames_sent > 0) {  // a sweep cut short before its first frame has no latency to speak of
      o.last_frame_to_map_s = stamp_seconds_between(o.last_frame_ns, now);
      o.first_frame_to_map_s = stamp_seconds_between(o.first_frame_ns, now);
    }
    ++maps_received;
    if (save_depth && m.width() > 0 && m.depth().size() == static_cast<std::size_t>(m.width()) * m.height()) {
      const cv::Mat depth(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                          const_cast<float*>(m.depth().data()));
      try {
        write_float_tiff(*save_depth + "/depth_" + std::to_string(m.sweep_id()) + ".tiff", depth);
      } catch (const InputError& e) {
        log_printf(LogLevel::error, "focusdepth replay: %s", e.what());  // a listener must not throw into DDS
      }
    }
    if (print_maps) {
      const std::string latency = o.frames_sent > 0 ? "last frame -> map " + format_ms(o.last_frame_to_map_s)
                                                    : "no frame sent";
      std::printf("sweep %u: %u/%u frames%s, coverage %.1f%%, %s\n", m.sweep_id(), m.frames_used(),
                  m.frames_expected(), m.complete() ? "" : " INCOMPLETE", m.coverage() * 100, latency.c_str());
      std::fflush(stdout);  // scripts follow these lines as they come
    }
    outcome_cv.notify_all();
  });

  // Discovery: every worker reports, and someone (depth_fit) takes SweepInfo and sends DepthMap.
  const Clock::time_point until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(discovery_s));
  if (!balance.wait_all_reported(until)) {
    throw std::runtime_error("not every focus worker 0.." + std::to_string(workers - 1) + " reported within " +
                             std::to_string(discovery_s) + " s");
  }
  const auto remaining = [&] { return std::chrono::duration_cast<milliseconds>(until - Clock::now()); };
  if (!frame_writer->wait_for_matched(workers, std::max(milliseconds(0), remaining())) ||
      !info_writer->wait_for_matched(1, std::max(milliseconds(0), remaining())) ||
      !map_reader->wait_for_matched(1, std::max(milliseconds(0), remaining()))) {
    throw std::runtime_error("the workers' frame readers or depth_fit were not discovered within " +
                             std::to_string(discovery_s) + " s");
  }
  // Matching is seen from our side first; a reader that has not matched us back yet drops what we send, and a
  // keep-last writer history does not wait for it. Let discovery finish on the far side too.
  std::this_thread::sleep_for(milliseconds(300));

  // The vehicle stand-in: VehicleState well within its 200 ms deadline, until the report is printed.
  std::unique_ptr<Writer<msg::VehicleState>> vehicle_writer;
  std::atomic<bool> vehicle_stop{false};
  std::thread vehicle_thread;
  if (vehicle_speed) {
    vehicle_writer = participant.make_writer<msg::VehicleState>();
    vehicle_thread = std::thread([&] {
      msg::VehicleState v;
      v.speed_mps(*vehicle_speed);
      v.accel_mps2(0.0);
      while (!vehicle_stop) {
        v.stamp_ns(stamp_now_ns());
        vehicle_writer->publish(v);
        std::this_thread::sleep_for(milliseconds(50));
      }
    });
  }
  struct JoinVehicle {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~JoinVehicle() {
      stop = true;
      if (thread.joinable()) thread.join();
    }
  } join_vehicle{vehicle_stop, vehicle_thread};

  std::size_t sent = 0, scheduled = 0;  // frames published; frames whose turn came (a refused one too)
  bool out_of_workers = false;
  const Clock::time_point start = Clock::now();
  const std::uint64_t start_ns = stamp_now_ns();
  for (int n = 0; n < sweeps && !out_of_workers && !stop_requested(); ++n) {
    ReplaySweep& s = recorded[static_cast<std::size_t>(n) % recorded.size()];
    const std::uint32_t id = first_id + static_cast<std::uint32_t>(n);
    {
      std::lock_guard lock(outcome_mutex);
      outcomes[id].frames_expected = static_cast<std::uint32_t>(s.frames.size());
    }
    s.info.stamp_ns(stamp_now_ns());
    s.info.sweep_id(id);
    if (!info_writer->publish(s.info)) throw std::runtime_error("sweep " + std::to_string(id) + ": SweepInfo refused");
    for (msg::FocalFrame& f : s.frames) {
      if (rate > 0 || original_rate) {
        const double at_s = original_rate ? offsets_s[std::min(scheduled, offsets_s.size() - 1)]
                                          : static_cast<double>(sent) / rate;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(at_s)));
      }
      ++scheduled;
      const std::optional<std::uint32_t> worker = balance.acquire(worker_timeout);
      if (!worker && stop_requested()) break;
      if (!worker) {
        out_of_workers = true;
        log_printf(LogLevel::error, "focusdepth replay: every worker was dropped; stopping at sweep %u", id);
        break;
      }
      f.worker_id(*worker);
      f.sweep_id(id);
      const std::uint64_t stamp = stamp_now_ns() - frame_age_ns;
      f.stamp_ns(stamp);
      if (!frame_writer->publish(f)) {
        log_printf(LogLevel::error, "focusdepth replay: sweep %u plane %u refused by DDS", id, f.plane_index());
        continue;
      }
      ++sent;
      std::lock_guard lock(outcome_mutex);
      SweepOutcome& o = outcomes[id];
      if (o.frames_sent++ == 0) o.first_frame_ns = stamp;
      o.last_frame_ns = stamp;
    }
  }
  const double send_s = std::chrono::duration<double>(Clock::now() - start).count();

  std::unique_lock lock(outcome_mutex);
  const Clock::time_point wait_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(wait_s));
  while (!stop_requested() && maps_received < outcomes.size() && Clock::now() < wait_until) {
    outcome_cv.wait_for(lock, milliseconds(50));
  }
  std::vector<double> last_to_map, first_to_map;
  std::size_t complete = 0, incomplete = 0, missing = 0;
  std::uint64_t frames_lost = 0, last_map_ns = start_ns;
  for (const auto& [id, o] : outcomes) {
    if (!o.map_received) {
      ++missing;
      frames_lost += o.frames_expected;
      continue;
    }
    (o.complete ? complete : incomplete) += 1;
    frames_lost += o.frames_expected - std::min(o.frames_used, o.frames_expected);
    if (o.frames_sent > 0) {
      last_to_map.push_back(o.last_frame_to_map_s * 1e3);
      first_to_map.push_back(o.first_frame_to_map_s * 1e3);
    }
    last_map_ns = std::max(last_map_ns, o.map_received_ns);
  }
  const double end_to_end_s = stamp_seconds_between(start_ns, last_map_ns);
  std::printf("replay: %zu sweeps, %zu of %zu frames sent in %.3f s (%.1f frames/s sent), %d worker(s)\n",
              outcomes.size(), sent, total_frames, send_s, static_cast<double>(sent) / send_s, workers);
  std::printf("replay: depth maps %zu complete, %zu incomplete, %zu missing; frames lost %llu (%llu at dropped "
              "workers); %.1f frames/s first frame -> last map\n",
              complete, incomplete, missing, static_cast<unsigned long long>(frames_lost),
              static_cast<unsigned long long>(balance.lost()),
              end_to_end_s > 0 ? static_cast<double>(sent) / end_to_end_s : 0.0);
  balance.print_workers();
  std::printf("replay: latency last frame -> DepthMap median %.2f ms, p95 %.2f ms, max %.2f ms; first frame -> "
              "DepthMap median %.1f ms\n",
              percentile(last_to_map, 0.5), percentile(last_to_map, 0.95), percentile(last_to_map, 1.0),
              percentile(first_to_map, 0.5));
  // The same, one key=value line for scripts (tests/bench/pipeline/run_throughput.sh prefixes "RESULT method=…"):
  // frames/s first frame -> last map; lost frames; sweeps without a complete map (incomplete or missing).
  std::printf(
      "replay: result workers=%d rate=%s fps=%.1f lost=%llu incomplete=%zu latency_median_ms=%.2f "
      "latency_p95_ms=%.2f\n",
      workers,
      rate > 0        ? format_rate(rate).c_str()
      : original_rate ? "original"
                      : "full",
      end_to_end_s > 0 ? static_cast<double>(sent) / end_to_end_s : 0.0, static_cast<unsigned long long>(frames_lost),
      incomplete + missing, percentile(last_to_map, 0.5), percentile(last_to_map, 0.95));
  std::fflush(stdout);
  if (cl.flag("--require-complete") && (complete != outcomes.size() || out_of_workers)) return 1;
  return 0;
}

const RegisterCommand kRegister{
    {"replay", "publish recorded sweeps over DDS in place of acquisition, and time the depth maps", kUsage, run}};

}  // namespace
}  // namespace focusdepth
