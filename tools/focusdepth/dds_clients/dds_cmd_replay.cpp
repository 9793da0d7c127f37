// focusdepth replay SWEEP.yaml... : recorded sweeps published from memory in place of acquisition (SweepInfo, then
// FocalFrame addressed to the focus workers), and the DepthMaps that come back timed and counted.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <focusdepth.h>

#include "camera/focal_frame_codec.hpp"
#include "focusdepth/command.hpp"
#include "dds/local_frame_sender.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "focusdepth/dds_clients/dds_cmd_replay_mcap.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "io/float_tiff.hpp"
#include "io/frame_io.hpp"
#include "io/sweep_manifest.hpp"
#include "optics/two_lens_optics.hpp"
#include "program/command_line.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"
#include "workers/worker_pool.hpp"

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
    "  --warmup N           send N sweeps more first (the first ids), paced as the rest, and leave them out of\n"
    "                       the report (default 0): services just started and a new writer are slow on their\n"
    "                       first sweeps, which a long-lived deployment pays once; the result line says warmup=N\n"
    "  --discovery-timeout S  wait this long for the workers and depth_fit (default 10), then once more with a\n"
    "                       new DDS participant\n"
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
// WorkerStatus are the worker's lifetime totals, so the first report of each worker is the baseline. Which worker
// gets the next frame is the WorkerPool's choice, as in acquisition: the least loaded (ties take turns), here with
// frames in flight as the load and at most `window` of them.
class WorkerWindow {
 public:
  WorkerWindow(int workers, int window) : window_(window), workers_(static_cast<std::size_t>(workers)) {}

  void on_status(const msg::WorkerStatus& s) {
    std::lock_guard lock(mutex_);
    if (s.worker_id() >= workers_.size()) return;
    Worker& w = workers_[s.worker_id()];
    if (w.dropped) return;
    const Clock::time_point now = Clock::now();
    const std::uint64_t done = s.processed() + s.errors();
    if (!w.base) w.base = done;
    if (done - *w.base > w.done) {
      w.done = done - *w.base;
      w.progress_at = now;
    }
    const std::uint64_t in_flight = std::min<std::uint64_t>(w.sent - w.done, UINT32_MAX);
    pool_.report({s.worker_id(), static_cast<std::uint32_t>(in_flight), s.processed(), s.errors()}, now);
    cv_.notify_all();
  }

  // True once every worker has reported (so it is running and its baseline is known).
  bool wait_all_reported(Clock::time_point until) {
    std::unique_lock lock(mutex_);
    return cv_.wait_until(lock, until, [&] {
      return std::all_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.base.has_value(); });
    });
  }

  // The least loaded live worker with room in its window, waiting for room. A worker whose frames have not
  // progressed for `worker_timeout` is dropped. nullopt when no worker is left, or on a signal.
  std::optional<std::uint32_t> acquire(Clock::duration worker_timeout) {
    std::unique_lock lock(mutex_);
    while (!stop_requested()) {
      const Clock::time_point now = Clock::now();
      drop_stalled(now, worker_timeout);
      const std::optional<std::uint32_t> best = pool_.choose();
      if (best && pool_.load(*best) < static_cast<std::uint64_t>(window_)) {
        Worker& w = workers_[*best];
        if (w.sent == w.done) w.progress_at = now;  // an idle worker's clock starts with its next frame
        ++w.sent;
        pool_.note_sent(*best);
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

  void drop_stalled(Clock::time_point now, Clock::duration worker_timeout) {
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      Worker& w = workers_[i];
      const std::uint64_t load = w.sent - w.done;
      if (w.dropped || load == 0 || now - w.progress_at <= worker_timeout) continue;
      w.dropped = true;
      pool_.remove(static_cast<std::uint32_t>(i));
      log_printf(LogLevel::warn, "focusdepth replay: worker %zu dropped: %llu frames not done for %.1f s", i,
                 static_cast<unsigned long long>(load), std::chrono::duration<double>(worker_timeout).count());
    }
  }

  const int window_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Worker> workers_;  // by worker id, the dropped ones too
  WorkerPool pool_;              // the live workers that reported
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

std::string format_s(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", seconds);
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

Clock::duration seconds_duration(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

struct ReplayOptions {
  std::vector<std::string> sweep_paths;
  std::optional<std::string> config;
  int workers = 1, sweeps = 1, window = 4;
  int warmup = 0;   // sweeps sent before the measured ones, left out of the report
  double rate = 0;  // frames/s, 0 = as fast as the workers take them
  bool original_rate = false;
  std::uint32_t first_id = 1;
  double discovery_s = 10, wait_s = 5;
  Clock::duration worker_timeout{};
  bool print_maps = false, require_complete = false;
  std::uint64_t frame_age_ns = 0;
  std::optional<std::string> save_depth;
  std::optional<double> vehicle_speed;
};

ReplayOptions parse_replay_options(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--config", true},
                              {"--workers", true},
                              {"--sweeps", true},
                              {"--rate", true},
                              {"--window", true},
                              {"--first-sweep-id", true},
                              {"--discovery-timeout", true},
                              {"--worker-timeout", true},
                              {"--wait", true},
                              {"--print-maps", false},
                              {"--warmup", true},
                              {"--vehicle-speed", true},
                              {"--save-depth", true},
                              {"--require-complete", false},
                              {"--original-rate", false},
                              {"--frame-age", true}});
  if (cl.positional().empty()) throw UsageError("missing argument: SWEEP.yaml");
  ReplayOptions o;
  o.sweep_paths = cl.positional();
  o.config = cl.value("--config");
  o.workers = cl.int_value("--workers", 1, 1, 1024);
  o.sweeps = cl.int_value("--sweeps", static_cast<int>(cl.positional().size()), 1, 1'000'000);
  o.rate = cl.double_value("--rate", 0.0, 0.0, 1e6);
  o.original_rate = cl.flag("--original-rate");
  if (o.original_rate && cl.value("--rate")) throw UsageError("--rate and --original-rate exclude each other");
  o.window = cl.int_value("--window", 4, 1, 64);
  o.warmup = cl.int_value("--warmup", 0, 0, 1000);
  o.first_id = static_cast<std::uint32_t>(cl.uint64_value("--first-sweep-id", 1));
  o.discovery_s = cl.double_value("--discovery-timeout", 10.0, 0.0, 600.0);
  o.worker_timeout = seconds_duration(cl.double_value("--worker-timeout", 2.0, 0.05, 600.0));
  o.wait_s = cl.double_value("--wait", 5.0, 0.0, 600.0);
  o.print_maps = cl.flag("--print-maps");
  o.require_complete = cl.flag("--require-complete");
  o.frame_age_ns = static_cast<std::uint64_t>(cl.double_value("--frame-age", 0.0, 0.0, 3600.0) * 1e9);
  o.save_depth = cl.value("--save-depth");
  if (cl.value("--vehicle-speed")) o.vehicle_speed = cl.double_value("--vehicle-speed", 0.0, -100.0, 100.0);
  return o;
}

// --original-rate: frame k goes out at start + offsets_s[k] (the recorded spacing, summed). Empty without it.
std::vector<double> frame_offsets_s(const std::vector<ReplaySweep>& recorded, const ReplayOptions& o) {
  std::vector<double> offsets_s;
  if (!o.original_rate) return offsets_s;
  offsets_s.push_back(0.0);
  for (double dt : original_intervals_s(recorded, o.warmup + o.sweeps)) offsets_s.push_back(offsets_s.back() + dt);
  std::printf("replay: original rate: %zu frames over %.3f s as recorded (%.1f frames/s)\n", offsets_s.size(),
              offsets_s.back(),
              offsets_s.back() > 0 ? static_cast<double>(offsets_s.size() - 1) / offsets_s.back() : 0.0);
  std::fflush(stdout);
  return offsets_s;
}

// The DepthMaps that come back, matched to the sweeps sent: the DDS listener reports each map, the sender each
// sweep and frame it publishes.
class MapCollector {
 public:
  // Sweeps below first_measured_id are the warm-up's (--warmup).
  MapCollector(std::optional<std::string> save_depth, bool print_maps, std::uint32_t first_measured_id)
      : save_depth_(std::move(save_depth)), print_maps_(print_maps), first_measured_id_(first_measured_id) {}

  void expect(std::uint32_t id, std::uint32_t frames) {
    std::lock_guard lock(mutex_);
    outcomes_[id].frames_expected = frames;
  }

  void note_sent(std::uint32_t id, std::uint64_t stamp) {
    std::lock_guard lock(mutex_);
    SweepOutcome& o = outcomes_[id];
    if (o.frames_sent++ == 0) o.first_frame_ns = stamp;
    o.last_frame_ns = stamp;
  }

  void on_map(const msg::DepthMap& m) {
    const std::uint64_t now = stamp_now_ns();
    std::lock_guard lock(mutex_);
    auto it = outcomes_.find(m.sweep_id());
    if (it == outcomes_.end() || it->second.map_received) return;  // not ours (another source), or a repeat
    SweepOutcome& o = it->second;
    o.map_received = true;
    o.map_received_ns = now;
    o.complete = m.complete();
    o.frames_used = m.frames_used();
    if (o.frames_sent > 0) {  // a sweep cut short before its first frame has no latency to speak of
      o.last_frame_to_map_s = stamp_seconds_between(o.last_frame_ns, now);
      o.first_frame_to_map_s = stamp_seconds_between(o.first_frame_ns, now);
    }
    ++maps_received_;
    if (save_depth_) save(m);
    if (print_maps_) print(m, o, m.sweep_id() < first_measured_id_);
    cv_.notify_all();
  }

  // Waits until every sweep sent has its map, wait_s has passed or a signal came; then what came back.
  std::map<std::uint32_t, SweepOutcome> wait(double wait_s) {
    std::unique_lock lock(mutex_);
    const Clock::time_point until = Clock::now() + seconds_duration(wait_s);
    while (!stop_requested() && maps_received_ < outcomes_.size() && Clock::now() < until) {
      cv_.wait_for(lock, milliseconds(50));
    }
    return outcomes_;
  }

 private:
  void save(const msg::DepthMap& m) const {
    if (m.width() == 0 || m.depth().size() != static_cast<std::size_t>(m.width()) * m.height()) return;
    const cv::Mat depth(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                        const_cast<float*>(m.depth().data()));
    try {
      write_float_tiff(*save_depth_ + "/depth_" + std::to_string(m.sweep_id()) + ".tiff", depth);
    } catch (const InputError& e) {
      log_printf(LogLevel::error, "focusdepth replay: %s", e.what());  // a listener must not throw into DDS
    }
  }

  static void print(const msg::DepthMap& m, const SweepOutcome& o, bool warmup) {
    const std::string latency =
        o.frames_sent > 0 ? "last frame -> map " + format_ms(o.last_frame_to_map_s) : "no frame sent";
    std::printf("sweep %u%s: %u/%u frames%s, coverage %.1f%%, %s\n", m.sweep_id(), warmup ? " (warm-up)" : "",
                m.frames_used(), m.frames_expected(), m.complete() ? "" : " INCOMPLETE", m.coverage() * 100,
                latency.c_str());
    std::fflush(stdout);  // scripts follow these lines as they come
  }

  const std::optional<std::string> save_depth_;
  const bool print_maps_;
  const std::uint32_t first_measured_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, SweepOutcome> outcomes_;
  std::size_t maps_received_ = 0;
};

// The endpoints of a replay: SweepInfo and FocalFrame out, WorkerStatus and DepthMap in.
struct ReplayLinks {
  std::unique_ptr<Writer<msg::SweepInfo>> info;
  std::unique_ptr<Writer<msg::FocalFrame>> frames;
  std::unique_ptr<LocalFrameSender> local_frames;  // dds: zero_copy: FocalFrame in place to the workers that can
  std::unique_ptr<Reader<msg::WorkerStatus>> status;
  std::unique_ptr<Reader<msg::DepthMap>> maps;
};

// Discovery: every worker reports, and someone (depth_fit) takes SweepInfo and sends DepthMap.
void wait_for_discovery(WorkerWindow& balance, const ReplayLinks& links, const ReplayOptions& o) {
  const Clock::time_point until = Clock::now() + seconds_duration(o.discovery_s);
  if (!balance.wait_all_reported(until)) {
    throw std::runtime_error("not every focus worker 0.." + std::to_string(o.workers - 1) + " reported within " +
                             format_s(o.discovery_s));
  }
  const auto remaining = [&] {
    return std::max(milliseconds(0), std::chrono::duration_cast<milliseconds>(until - Clock::now()));
  };
  if (!links.frames->wait_for_matched(o.workers, remaining()) || !links.info->wait_for_matched(1, remaining()) ||
      !links.maps->wait_for_matched(1, remaining())) {
    throw std::runtime_error("the workers' frame readers or depth_fit were not discovered within " +
                             format_s(o.discovery_s));
  }
  // Matching is seen from our side first; a reader that has not matched us back yet drops what we send, and a
  // keep-last writer history does not wait for it. Let discovery finish on the far side too.
  std::this_thread::sleep_for(milliseconds(300));
  // Zero-copy: every worker's local reader shown to see our writer before the first sweep, so that the run is
  // measured on one path; one that does not (zero_copy off there, another host) gets the sequence topic.
  if (links.local_frames && !links.local_frames->wait_ready(static_cast<std::uint32_t>(o.workers), remaining())) {
    log_printf(LogLevel::warn,
               "focusdepth replay: zero_copy: not every worker's local reader answered within %g s; "
               "those get the sequence topic until they do",
               o.discovery_s);
  }
}

// One attempt at a replay's DDS side: the participant, its endpoints and what they collect. The endpoints go first
// (declared last), then the state their callbacks write to, then the participant.
struct ReplaySession {
  ReplaySession(const DdsSettings& settings, const ReplayOptions& o)
      : participant(settings, "replay"),
        balance(o.workers, o.window),
        maps(o.save_depth, o.print_maps, o.first_id + static_cast<std::uint32_t>(o.warmup)) {
    links.info = participant.make_writer<msg::SweepInfo>();
    links.frames = participant.make_writer<msg::FocalFrame>();
    if (settings.zero_copy) {
      // Every worker's local writer from the start: a worker that starts after us is a late joiner on it.
      links.local_frames = std::make_unique<LocalFrameSender>(participant);
      for (int k = 0; k < o.workers; ++k) links.local_frames->prepare(static_cast<std::uint32_t>(k));
    }
    links.status =
        participant.make_reader<msg::WorkerStatus>([this](const msg::WorkerStatus& s) { balance.on_status(s); });
    links.maps = participant.make_reader<msg::DepthMap>([this](const msg::DepthMap& m) { maps.on_map(m); });
  }
  DdsParticipant participant;
  WorkerWindow balance;
  MapCollector maps;
  ReplayLinks links;
};

// --vehicle-speed: VehicleState well within its 200 ms deadline, for as long as this lives.
class VehicleStandIn {
 public:
  VehicleStandIn(DdsParticipant& participant, double speed_mps)
      : writer_(participant.make_writer<msg::VehicleState>()), thread_([this, speed_mps] { publish(speed_mps); }) {}
  ~VehicleStandIn() {
    stop_ = true;
    thread_.join();
  }
  VehicleStandIn(const VehicleStandIn&) = delete;
  VehicleStandIn& operator=(const VehicleStandIn&) = delete;

 private:
  void publish(double speed_mps) {
    msg::VehicleState v;
    v.speed_mps(speed_mps);
    v.accel_mps2(0.0);
    while (!stop_) {
      v.stamp_ns(stamp_now_ns());
      writer_->publish(v);
      std::this_thread::sleep_for(milliseconds(50));
    }
  }

  std::unique_ptr<Writer<msg::VehicleState>> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct SendResult {
  std::size_t sent = 0;  // frames published
  bool out_of_workers = false;
  double send_s = 0;
  std::uint64_t start_ns = 0;
};

// Each sweep's SweepInfo, then its frames, each to the worker the window gives it, paced by --rate or
// --original-rate; until the sweeps are sent, every worker was dropped, or a signal came.
SendResult publish_sweeps(std::vector<ReplaySweep>& recorded, const ReplayOptions& o,
                          const std::vector<double>& offsets_s, const ReplayLinks& links, WorkerWindow& balance,
                          MapCollector& maps) {
  SendResult r;
  std::size_t scheduled = 0;  // frames whose turn came (a refused one too)
  std::size_t paced = 0;      // frames published since pace_start (--rate)
  const Clock::time_point start = Clock::now();
  Clock::time_point measured_start = start, pace_start = start;
  r.start_ns = stamp_now_ns();
  for (int n = 0; n < o.warmup + o.sweeps && !r.out_of_workers && !stop_requested(); ++n) {
    if (n == o.warmup && n > 0) {  // the report starts here
      // A warm-up that fell behind its pace must not make the measured sweeps a burst: their pace starts anew,
      // one frame interval after the last warm-up frame's slot at the earliest.
      measured_start = Clock::now();
      r.start_ns = stamp_now_ns();
      if (o.rate > 0) pace_start = std::max(measured_start, pace_start + seconds_duration(paced / o.rate));
      paced = 0;
    }
    ReplaySweep& s = recorded[static_cast<std::size_t>(n) % recorded.size()];
    const std::uint32_t id = o.first_id + static_cast<std::uint32_t>(n);
    maps.expect(id, static_cast<std::uint32_t>(s.frames.size()));
    s.info.stamp_ns(stamp_now_ns());
    s.info.sweep_id(id);
    if (!links.info->publish(s.info)) throw std::runtime_error("sweep " + std::to_string(id) + ": SweepInfo refused");
    for (msg::FocalFrame& f : s.frames) {
      if (o.rate > 0 || o.original_rate) {
        const double at_s = o.original_rate ? offsets_s[std::min(scheduled, offsets_s.size() - 1)]
                                            : static_cast<double>(paced) / o.rate;
        std::this_thread::sleep_until((o.original_rate ? start : pace_start) + seconds_duration(at_s));
      }
      ++scheduled;
      const std::optional<std::uint32_t> worker = balance.acquire(o.worker_timeout);
      if (!worker && stop_requested()) break;
      if (!worker) {
        r.out_of_workers = true;
        log_printf(LogLevel::error, "focusdepth replay: every worker was dropped; stopping at sweep %u", id);
        break;
      }
      f.worker_id(*worker);
      f.sweep_id(id);
      const std::uint64_t stamp = stamp_now_ns() - o.frame_age_ns;
      f.stamp_ns(stamp);
      const bool local = links.local_frames && links.local_frames->publish(f);
      if (!local && !links.frames->publish(f)) {
        log_printf(LogLevel::error, "focusdepth replay: sweep %u plane %u refused by DDS", id, f.plane_index());
        continue;
      }
      ++paced;
      if (n >= o.warmup) ++r.sent;
      maps.note_sent(id, stamp);
    }
  }
  r.send_s = std::chrono::duration<double>(Clock::now() - measured_start).count();
  return r;
}

// The report: frames sent and lost, depth maps complete / incomplete / missing, each worker, the latencies. True
// when every sweep came back complete.
bool print_report(const std::map<std::uint32_t, SweepOutcome>& outcomes, const SendResult& r, std::size_t total_frames,
                  const ReplayOptions& options, const std::string& rate, const WorkerWindow& balance,
                  const LocalFrameSender* local) {
  const int workers = options.workers;
  const std::uint32_t first_measured = options.first_id + static_cast<std::uint32_t>(options.warmup);
  std::size_t measured = 0;
  std::vector<double> last_to_map, first_to_map;
  std::size_t complete = 0, incomplete = 0, missing = 0;
  std::uint64_t frames_lost = 0, last_map_ns = r.start_ns;
  for (const auto& [id, o] : outcomes) {
    if (id < first_measured) continue;  // --warmup
    ++measured;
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
  const double end_to_end_s = stamp_seconds_between(r.start_ns, last_map_ns);
  std::printf("replay: %zu sweeps, %zu of %zu frames sent in %.3f s (%.1f frames/s sent), %d worker(s)\n", measured,
              r.sent, total_frames, r.send_s, static_cast<double>(r.sent) / r.send_s, workers);
  std::printf(
      "replay: depth maps %zu complete, %zu incomplete, %zu missing; frames lost %llu (%llu at dropped "
      "workers); %.1f frames/s first frame -> last map\n",
      complete, incomplete, missing, static_cast<unsigned long long>(frames_lost),
      static_cast<unsigned long long>(balance.lost()),
      end_to_end_s > 0 ? static_cast<double>(r.sent) / end_to_end_s : 0.0);
  balance.print_workers();
  if (local) {
    std::printf(
        "replay: %llu frames zero-copy (data sharing), %llu loans or writes refused, %llu sent on the "
        "sequence topic as the worker's local history was full%s%s\n",
        static_cast<unsigned long long>(local->frames_sent()), static_cast<unsigned long long>(local->failures()),
        static_cast<unsigned long long>(local->overflows()), local->failures() > 0 ? ": " : "",
        local->failures() > 0 ? local->last_error().c_str() : "");
  }
  std::printf("replay: latency last frame -> DepthMap median %.2f ms, p95 %.2f ms, max %.2f ms; first frame -> "
              "DepthMap median %.1f ms\n",
              percentile(last_to_map, 0.5), percentile(last_to_map, 0.95), percentile(last_to_map, 1.0),
              percentile(first_to_map, 0.5));
  // The same, one key=value line for scripts (tests/bench/pipeline/run_throughput.sh prefixes "RESULT method=…"):
  // frames/s first frame -> last map; lost frames; sweeps without a complete map (incomplete or missing).
  std::printf(
      "replay: result workers=%d rate=%s fps=%.1f lost=%llu incomplete=%zu latency_median_ms=%.2f "
      "latency_p95_ms=%.2f warmup=%d\n",
      workers, rate.c_str(), end_to_end_s > 0 ? static_cast<double>(r.sent) / end_to_end_s : 0.0,
      static_cast<unsigned long long>(frames_lost), incomplete + missing, percentile(last_to_map, 0.5),
      percentile(last_to_map, 0.95), options.warmup);
  std::fflush(stdout);
  return complete == measured;
}

// A new writer's first samples each took a fresh 300 KB payload (glibc maps every allocation that large anew, a
// page fault per 4 KB as it is serialized): the first 16 FocalFrames of a replay took 0.8–5 ms to publish instead
// of 0.05–0.2 (0.05–0.26 with this). Payloads up to 4 MB come from the heap instead, which is touched once here and
// kept.
void prepare_frame_memory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  std::vector<std::vector<char>> blocks;
  for (int n = 0; n < 32; ++n) blocks.emplace_back(std::size_t{1} << 20, '\1');
#endif
}

// --rate as the result line gives it: "751", "12.5"; or "original", "full".
std::string rate_label(const ReplayOptions& o) {
  if (o.original_rate) return "original";
  if (o.rate <= 0) return "full";
  char text[32];
  std::snprintf(text, sizeof text, "%g", o.rate);
  return text;
}

int run(const std::vector<std::string>& args) {
  if (std::find(args.begin(), args.end(), "--mcap") != args.end()) return run_replay_mcap(args);  // a recording
  const ReplayOptions o = parse_replay_options(args);
  stop_on_signals();
  prepare_frame_memory();
  std::vector<ReplaySweep> recorded;
  for (const std::string& path : o.sweep_paths) recorded.push_back(load_replay_sweep(path));
  std::size_t total_frames = 0;
  for (int n = o.warmup; n < o.warmup + o.sweeps; ++n)  // the measured sweeps
    total_frames += recorded[static_cast<std::size_t>(n) % recorded.size()].frames.size();
  const std::vector<double> offsets_s = frame_offsets_s(recorded, o);

  const DdsSettings settings = command_dds_settings(o.config);
  const std::unique_ptr<ReplaySession> session =
      discover_with_new_participants([&] { return std::make_unique<ReplaySession>(settings, o); },
                                     [&](ReplaySession& s) { wait_for_discovery(s.balance, s.links, o); });
  DdsParticipant& participant = session->participant;
  WorkerWindow& balance = session->balance;
  MapCollector& maps = session->maps;
  const ReplayLinks& links = session->links;

  std::optional<VehicleStandIn> vehicle;
  if (o.vehicle_speed) vehicle.emplace(participant, *o.vehicle_speed);  // until the report is printed
  const SendResult sent = publish_sweeps(recorded, o, offsets_s, links, balance, maps);
  const bool all_complete =
      print_report(maps.wait(o.wait_s), sent, total_frames, o, rate_label(o), balance, links.local_frames.get());
  if (o.require_complete && (!all_complete || sent.out_of_workers)) return 1;
  return 0;
}

const RegisterCommand kRegister{
    {"replay", "publish recorded sweeps over DDS in place of acquisition, and time the depth maps", kUsage, run}};

}  // namespace
}  // namespace focusdepth
