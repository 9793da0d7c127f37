// focusdepth record -o DIR : live sweeps (SweepInfo + every worker's FocalFrame) written to DIR/sweep_<id>/ as frame
// files and a sweep.yaml that `focusdepth depth` and `focusdepth replay` read. A sweep is written only whole: all
// its planes received, then staged and renamed into place (AtomicOutputDir), so DIR never holds a half sweep.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <focusdepth.h>

#include "camera/focal_frame_codec.hpp"
#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "config/deployment_file.hpp"
#include "dds/participant.hpp"
#include "dds/topic_names.hpp"
#include "dds/topics.hpp"
#include "focusdepth/dds_clients/dds_cmd_record_mcap.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "io/atomic_output.hpp"
#include "io/frame_io.hpp"
#include "io/sweep_manifest.hpp"
#include "optics/two_lens_optics.hpp"
#include "program/log.hpp"
#include "program/progress.hpp"
#include "program/stop_signal.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

using Clock = std::chrono::steady_clock;

// SIGINT/SIGTERM: stop taking sweeps; a sweep being written is finished (the flag is read between sweeps), the
// incomplete ones are discarded, and DDS is shut down cleanly (so it releases its shared memory).

const char* const kUsage =
    "usage: focusdepth record -o DIR [options]\n"
    "Records live sweeps: takes SweepInfo and every focus worker's FocalFrame (as acquisition publishes them) and\n"
    "writes each sweep, once all its planes arrived, to DIR/sweep_<id>/ (id zero-padded to 6 digits): frame_NNN.png\n"
    "(8- or 16-bit, as received) and a sweep.yaml with each plane's focus distance, its frame stamp and, when the\n"
    "deployment's optics give the SweepInfo's focal powers, the optics. A sweep directory appears whole or not at\n"
    "all. A sweep still missing frames --sweep-timeout after its last sign of life (an aborted sweep, lost frames)\n"
    "is skipped, never written. Prints one line per sweep and a summary.\n\n"
    "options:\n"
    "  -o DIR              output directory (made if missing; must not hold sweep_* entries already)\n"
    "  --config FILE       deployment file: its dds: section, and its optics: section (default: local.xml, or env)\n"
    "  --sweeps N          stop after N sweeps recorded (default: until --timeout or Ctrl-C)\n"
    "  --timeout S         stop after S seconds (default 0: none); with --sweeps, fewer than N by then is an error\n"
    "  --sweep-timeout S   an incomplete sweep with no news this long is skipped (default 3)\n"
    "  --max-sweep-mb M    frames held for one sweep, at most (default 320: 256 planes of the largest FocalFrame);\n"
    "                      all sweeps being collected hold at most twice that. A frame beyond, or of a plane\n"
    "                      outside 1..256 or its SweepInfo's plane_count, is refused (counted in the summary)\n"
    "Progress (sweeps recorded) on stderr on a terminal only (FOCUSDEPTH_PROGRESS=1 forces it on, 0 off).\n"
    "exit: 0 done (also on Ctrl-C/SIGTERM), 1 fewer than --sweeps N by --timeout, 2 bad option, config or DIR\n"
    "\nfocusdepth record --mcap FILE [--config FILE] [--seconds S] [--sweeps N]: every topic instead, into one MCAP\n"
    "file (new; written whole at the end) for Foxglove; --sweeps counts whole sweeps (dds_cmd_record_mcap.cpp)\n";

constexpr std::size_t kMaxSweepsInFlight = 8;  // a memory guard: ~2.5 MB a sweep of 8 VGA frames
constexpr std::uint32_t kMaxPlanes = 256;       // SweepInfo's bound
constexpr double kDefaultMaxSweepMb = 320.0;     // 256 planes × 1310720 bytes (the FocalFrame pixel bound)

// A sweep being collected from the two topics; frames may arrive before their SweepInfo.
struct PendingSweep {
  std::optional<msg::SweepInfo> info;
  std::map<std::uint32_t, msg::FocalFrame> frames;  // by plane index; a resent frame is kept once
  std::size_t bytes = 0;                            // Σ frames' pixel bytes
  Clock::time_point last_news = Clock::now();
};

// What the collector hands to the writer: a whole sweep, or one given up and why.
struct FinishedSweep {
  std::uint32_t id = 0;
  PendingSweep sweep;
  bool complete = false;
  std::string reason;  // for an incomplete one
};

// Sorts the samples of both topics into sweeps. Called from the DDS listener threads (on_info, on_frame) and the
// main thread (take_finished), hence the lock; the listeners only copy the sample in.
class SweepCollector {
 public:
  // Memory bounds: a sweep holds at most max_sweep_bytes of frames, all sweeps twice that.
  explicit SweepCollector(std::size_t max_sweep_bytes) : max_sweep_bytes_(max_sweep_bytes) {}

  void on_info(const msg::SweepInfo& info) {
    std::lock_guard lock(mutex_);
    const auto done = finished_.find(info.sweep_id());
    if (done != finished_.end()) {
      if (done->second == info.stamp_ns()) return;  // the sweep we already finished
      finished_.erase(done);  // same id, another sweep: acquisition was restarted
    }
    PendingSweep& s = pending_[info.sweep_id()];
    s.info = info;
    // Frames that came first for planes the sweep does not have are refused now.
    for (auto it = s.frames.begin(); it != s.frames.end();) {
      if (it->first <= info.plane_count()) {
        ++it;
        continue;
      }
      release(s, it->second);
      it = s.frames.erase(it);
      ++refused_frames_;
    }
    s.last_news = Clock::now();
    cv_.notify_all();
  }

  void on_frame(const msg::FocalFrame& frame) {
    std::lock_guard lock(mutex_);
    if (finished_.count(frame.sweep_id())) {
      ++late_frames_;  // resent after the sweep was complete, or of a sweep already given up
      return;
    }
    PendingSweep& s = pending_[frame.sweep_id()];
    s.last_news = Clock::now();
    const std::uint32_t planes = s.info ? std::min(s.info->plane_count(), kMaxPlanes) : kMaxPlanes;
    const std::size_t bytes = frame.pixels().size();
    if (s.frames.count(frame.plane_index())) {
      ++duplicate_frames_;
    } else if (frame.plane_index() < 1 || frame.plane_index() > planes || s.bytes + bytes > max_sweep_bytes_ ||
               held_bytes_ + bytes > 2 * max_sweep_bytes_) {
      ++refused_frames_;  // a malformed or runaway sender must not take the memory of the whole recording
    } else {
      s.frames.emplace(frame.plane_index(), frame);
      s.bytes += bytes;
      held_bytes_ += bytes;
    }
    cv_.notify_all();
  }

  void wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout);
  }

  // Sweeps complete now, and incomplete ones silent for `timeout` (or beyond the memory guard, oldest first).
  // With `flush`, every sweep left is given up (the end of the recording).
  std::vector<FinishedSweep> take_finished(Clock::duration timeout, bool flush) {
    std::lock_guard lock(mutex_);
    std::vector<FinishedSweep> out;
    const Clock::time_point now = Clock::now();
    for (auto it = pending_.begin(); it != pending_.end();) {
      PendingSweep& s = it->second;
      const bool complete = s.info && s.info->plane_count() > 0 && s.frames.size() >= s.info->plane_count() &&
                            all_planes(s);
      const bool silent = now - s.last_news > timeout;
      const bool crowded = pending_.size() > kMaxSweepsInFlight && it == pending_.begin();
      if (!complete && !silent && !crowded && !flush) {
        ++it;
        continue;
      }
      FinishedSweep f;
      f.id = it->first;
      f.complete = complete;
      if (!complete) {
        f.reason = flush     ? "discarded: the recording ended"
                   : crowded ? "too many sweeps in flight"
                             : "nothing new for " + seconds_text(timeout);
      }
      finished_[f.id] = s.info ? s.info->stamp_ns() : 0;
      held_bytes_ -= s.bytes;
      f.sweep = std::move(s);
      it = pending_.erase(it);
      out.push_back(std::move(f));
    }
    return out;
  }

  std::uint64_t duplicate_frames() const {
    std::lock_guard lock(mutex_);
    return duplicate_frames_;
  }
  std::uint64_t late_frames() const {
    std::lock_guard lock(mutex_);
    return late_frames_;
  }
  std::uint64_t refused_frames() const {
    std::lock_guard lock(mutex_);
    return refused_frames_;
  }

 private:
  void release(PendingSweep& s, const msg::FocalFrame& frame) {
    s.bytes -= frame.pixels().size();
    held_bytes_ -= frame.pixels().size();
  }

  static bool all_planes(const PendingSweep& s) {
    for (std::uint32_t p = 1; p <= s.info->plane_count(); ++p) {
      if (!s.frames.count(p)) return false;
    }
    return true;
  }

  static std::string seconds_text(Clock::duration d) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", std::chrono::duration<double>(d).count());
    return text;
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, PendingSweep> pending_;
  std::map<std::uint32_t, std::uint64_t> finished_;  // sweep id → its SweepInfo stamp (0 if none came)
  std::uint64_t duplicate_frames_ = 0, late_frames_ = 0, refused_frames_ = 0;
  const std::size_t max_sweep_bytes_;
  std::size_t held_bytes_ = 0;  // Σ pending sweeps' bytes
};

std::string sweep_dir_name(std::uint32_t id) {
  char name[32];
  std::snprintf(name, sizeof name, "sweep_%06u", id);
  return name;
}

std::string frame_file_name(std::uint32_t plane) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%03u.png", plane);
  return name;
}

// The deployment's optics (acquisition plans with them: defaults without an optics: section) are written to the
// manifest only when they give the SweepInfo's focal power of every plane: then they are the optics the sweep was
// taken with, and replay recomputes the same powers.
bool optics_explain(const TwoLensOptics& optics, const msg::SweepInfo& info) {
  if (info.power_dpt().size() != info.distance_m().size() || info.distance_m().empty()) return false;
  for (std::size_t i = 0; i < info.distance_m().size(); ++i) {
    if (!(std::abs(optics.focal_power_dpt(info.distance_m()[i]) - info.power_dpt()[i]) < 1e-6)) return false;
  }
  return true;
}

// A complete sweep as a manifest and its images (views into the samples). Throws InputError naming the sweep and
// plane when a frame cannot be recorded as it is (malformed, 32-bit float, a size other than the SweepInfo's).
struct SweepToWrite {
  SweepManifest manifest;
  std::vector<cv::Mat> images;  // manifest.frames[i]'s pixels
};

SweepToWrite prepare_sweep(std::uint32_t id, const PendingSweep& s, const std::optional<OpticsParams>& optics) {
  const msg::SweepInfo& info = *s.info;
  const std::string where = "sweep " + std::to_string(id);
  if (s.frames.size() != info.plane_count()) {
    throw InputError(where + ": " + std::to_string(s.frames.size()) + " frames for " +
                     std::to_string(info.plane_count()) + " planes (a frame's plane_index is outside the sweep)");
  }
  const bool info_distances = info.distance_m().size() == info.plane_count();
  SweepToWrite out;
  FrameSizeCheck sizes;
  for (const auto& [plane, frame] : s.frames) {
    cv::Mat image = decode_focal_frame(frame);
    if (image.depth() != CV_8U && image.depth() != CV_16U) {
      throw InputError(where + " plane " + std::to_string(plane) +
                       ": 32-bit float frames cannot be recorded (frame files are 8- or 16-bit PNG)");
    }
    if (image.cols != static_cast<int>(info.width()) || image.rows != static_cast<int>(info.height())) {
      throw InputError(where + " plane " + std::to_string(plane) + ": frame is " + size_text(image.size()) +
                       ", the SweepInfo says " + std::to_string(info.width()) + "×" + std::to_string(info.height()));
    }
    sizes.check(image, where + " plane " + std::to_string(plane));
    SweepFrame f;
    f.file = frame_file_name(plane);
    f.index = static_cast<int>(plane);
    const double d = info_distances ? info.distance_m()[plane - 1] : frame.focus_distance_m();
    if (std::isfinite(d) && d > 0) f.focus_distance_m = d;
    f.stamp_ns = static_cast<std::int64_t>(frame.stamp_ns());
    out.manifest.frames.push_back(std::move(f));
    out.images.push_back(image);
  }
  // Distances for every frame or none (the manifest's rule): a frame without one drops them all.
  const bool all_distances =
      std::all_of(out.manifest.frames.begin(), out.manifest.frames.end(),
                  [](const SweepFrame& f) { return f.focus_distance_m.has_value(); });
  if (!all_distances) {
    for (SweepFrame& f : out.manifest.frames) f.focus_distance_m.reset();
  }
  if (optics && all_distances && optics_explain(TwoLensOptics(*optics), info)) out.manifest.optics = *optics;
  out.manifest.path = where;
  out.manifest.validate();
  return out;
}

// Writes the sweep to `dir` whole (staged, then renamed). Returns the directory.
std::string write_sweep(const SweepToWrite& s, const std::string& dir) {
  AtomicOutputDir out(dir);
  // Compression level 1: recording must keep up with the camera; the pixels are the same at any level.
  const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, 1};
  for (std::size_t i = 0; i < s.images.size(); ++i) out.write_image(s.manifest.frames[i].file, s.images[i], png);
  s.manifest.save(out.staged_path("sweep.yaml"));
  out.commit();
  return dir;
}

// DIR made if missing, writable (probed: permission bits say nothing for root), and free of earlier recordings.
void prepare_output_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir + ": cannot make the output directory" + (ec ? ": " + ec.message() : ""));
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("sweep_", 0) == 0) {
      throw InputError(dir + ": already holds recorded sweeps (" + entry.path().filename().string() +
                       "); record into an empty or new directory");
    }
  }
  const std::string probe = (fs::path(dir) / ".record-probe").string();
  write_file_atomically(probe, "");
  fs::remove(probe, ec);
}

std::string range_text(double a, double b) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f-%.2f m", a, b);
  return text;
}

int run(const std::vector<std::string>& args) {
  if (std::find(args.begin(), args.end(), "--mcap") != args.end()) return run_record_mcap(args);  // all topics
  const CommandLine cl(args, {{"-o", true}, {"--config", true}, {"--sweeps", true}, {"--timeout", true},
                              {"--sweep-timeout", true}, {"--max-sweep-mb", true}});
  cl.expect_positional(0, "");
  const std::string dir = cl.required("-o");
  const int target = cl.int_value("--sweeps", 0, 1, 1'000'000);
  const double timeout_s = cl.double_value("--timeout", 0, 0, 1e6);  // 0: none
  const auto sweep_timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(cl.double_value("--sweep-timeout", 3.0, 0.1, 600.0)));
  const auto max_sweep_bytes =
      static_cast<std::size_t>(cl.double_value("--max-sweep-mb", kDefaultMaxSweepMb, 1.0, 65536.0) * 1024 * 1024);
  const std::optional<std::string> config = cl.value("--config");
  const DdsSettings settings = command_dds_settings(config);
  std::optional<OpticsParams> optics = OpticsParams{};
  if (config) {
    YamlSection root = load_deployment(*config);
    YamlSection o = root.section("optics");
    optics = OpticsParams::from_yaml(o);
  }
  prepare_output_dir(dir);

  stop_on_signals();
  DdsParticipant participant(settings, "record");
  SweepCollector collector(max_sweep_bytes);
  // No worker filter: every worker's frames. Declared after the collector, so they are closed before it goes.
  auto info_reader = participant.make_reader<msg::SweepInfo>([&](const msg::SweepInfo& i) { collector.on_info(i); });
  auto frame_reader =
      participant.make_reader<msg::FocalFrame>([&](const msg::FocalFrame& f) { collector.on_frame(f); });
  std::printf("record: listening on %s and %s (domain %d), writing to %s\n",
              topic_names(topic::kSweepInfo, settings.naming).topic.c_str(),
              topic_names(topic::kFocalFrame, settings.naming).topic.c_str(), settings.domain_id, dir.c_str());
  std::fflush(stdout);

  const Clock::time_point start = Clock::now();
  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  int recorded = 0, skipped = 0, unseen = 0;
  std::uint64_t frames_written = 0;
  ProgressDisplay progress("record: sweeps", static_cast<std::size_t>(target));  // 0: until stopped
  const auto handle = [&](std::vector<FinishedSweep> finished) {
    if (!finished.empty()) progress.clear();  // the sweep lines below go to the same terminal
    const int recorded_before = recorded;
    for (FinishedSweep& f : finished) {
      const std::size_t planes = f.sweep.info ? f.sweep.info->plane_count() : 0;
      if (!f.complete) {
        if (f.sweep.frames.empty()) {  // announced, but none of its frames seen: before we started, or aborted
          ++unseen;
          continue;
        }
        ++skipped;
        const std::string of = f.sweep.info ? std::to_string(planes) : "? (no SweepInfo)";
        std::printf("sweep %u: skipped, incomplete: %zu/%s frames (%s)\n", f.id, f.sweep.frames.size(), of.c_str(),
                    f.reason.c_str());
        std::fflush(stdout);
        continue;
      }
      if (target > 0 && recorded >= target) continue;  // more than asked for came in the same batch
      std::optional<SweepToWrite> prepared;
      try {
        prepared = prepare_sweep(f.id, f.sweep, optics);
      } catch (const InputError& e) {  // this sweep's data; the recording goes on
        ++skipped;
        std::printf("sweep %u: skipped: %s\n", f.id, e.what());
        std::fflush(stdout);
        continue;
      }
      std::string out = (fs::path(dir) / sweep_dir_name(f.id)).string();
      for (int n = 2; fs::exists(out); ++n) {  // a restarted acquisition repeats ids
        out = (fs::path(dir) / (sweep_dir_name(f.id) + "." + std::to_string(n))).string();
      }
      write_sweep(*prepared, out);  // an output error (disk full, DIR gone) ends the recording: InputError
      ++recorded;
      frames_written += prepared->images.size();
      const auto& fr = prepared->manifest.frames;
      const double span_s = (static_cast<double>(*fr.back().stamp_ns) - static_cast<double>(*fr.front().stamp_ns)) * 1e-9;
      const std::string range = prepared->manifest.has_distances()
                                    ? range_text(*fr.front().focus_distance_m, *fr.back().focus_distance_m)
                                    : std::string("no distances");
      std::printf("sweep %u: %zu/%zu frames, %s, taken in %.3f s%s -> %s\n", f.id, fr.size(), planes, range.c_str(),
                  span_s, prepared->manifest.optics ? ", optics" : "", out.c_str());
      std::fflush(stdout);
    }
    progress.advance(static_cast<std::size_t>(recorded - recorded_before));  // redrawn below the sweep lines
  };

  const char* ended = "stopped (signal)";
  while (!stop_requested()) {
    if (target > 0 && recorded >= target) {
      ended = "sweeps recorded";
      break;
    }
    if (timeout_s > 0 && Clock::now() >= deadline) {
      ended = "timeout";
      break;
    }
    collector.wait(std::chrono::milliseconds(50));
    handle(collector.take_finished(sweep_timeout, false));
  }
  frame_reader.reset();  // no more samples while the rest is flushed
  info_reader.reset();
  // Sweeps complete by now are kept (unless N were recorded already); the rest is discarded.
  handle(collector.take_finished(sweep_timeout, true));
  progress.finish();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("record: %d sweeps recorded (%llu frames) in %.1f s, %d skipped incomplete, %d announced without frames; "
              "%llu duplicate and %llu late frames ignored, %llu refused (outside the sweep or over --max-sweep-mb); "
              "%s\n",
              recorded, static_cast<unsigned long long>(frames_written), elapsed, skipped, unseen,
              static_cast<unsigned long long>(collector.duplicate_frames()),
              static_cast<unsigned long long>(collector.late_frames()),
              static_cast<unsigned long long>(collector.refused_frames()), ended);
  std::fflush(stdout);
  if (target > 0 && recorded < target && !stop_requested()) {
    log_printf(LogLevel::error, "focusdepth record: only %d of %d sweeps recorded within %.1f s", recorded, target,
               timeout_s);
    return 1;
  }
  return 0;
}

const RegisterCommand kRegister{
    {"record", "record live sweeps from DDS to a directory of frames and sweep.yaml files", kUsage, run}};

}  // namespace
}  // namespace focusdepth
