#include "depth_fit/depth_fit_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "config/config_error.hpp"
#include "dds/stamp.hpp"
#include "depth_fit/depth_fit_inputs.hpp"
#include "io/atomic_output.hpp"
#include "io/depth_colormap.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

constexpr const char* kService = "depth_fit";
constexpr std::size_t kMaxPngBacklog = 4;  // a slow disk drops pictures, never holds depth back
constexpr std::size_t kInboxCapacity = 512;  // samples waiting to be folded; beyond, the listener waits (and DDS)
// Map buffers kept for reuse: a model fit's sweep (every map, handed back when it finishes) and a few workers' worth
// in flight.
constexpr std::size_t kSpareMaps = 64;

DepthFitCore::Clock::time_point now() { return DepthFitCore::Clock::now(); }

// glibc hands a freed heap top back to the kernel, so each sweep's new estimator state (about 4 MB at VGA) comes back
// as fresh pages, a fault every 4 KB: ~25% of depth_fit's CPU per frame (docs/performance.md). Keep up to 64 MB of
// free heap instead, and take every map and state buffer (up to 4 MB) from the heap rather than from mmap.
void keep_freed_sweep_memory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
#endif
}

// The first sweeps after start-up found their estimators' state, scratch and depth map buffers in fresh heap, a
// page fault every 4 KB: depth_fit fell behind by 20–65 ms in the first two or three sweeps of a paced replay (and
// their maps were 50–100 ms late). Touch that much heap once, on the thread that folds (its allocations come from
// its own malloc arena), and hand it back to the allocator, which keeps it (keep_freed_sweep_memory): the sweeps
// then start on pages already mapped.
constexpr std::size_t kPrefaultBytes = 32u << 20;
constexpr std::size_t kPrefaultBlock = 1u << 20;  // below M_MMAP_THRESHOLD: from the heap, like the sweeps' buffers

void prefault_sweep_memory() {
  std::vector<std::vector<char>> blocks;
  for (std::size_t n = 0; n < kPrefaultBytes; n += kPrefaultBlock) blocks.emplace_back(kPrefaultBlock, '\1');
}

void copy_mat(const cv::Mat& m, std::vector<float>& out) {
  out.resize(m.total());
  for (int r = 0; r < m.rows; ++r) std::copy(m.ptr<float>(r), m.ptr<float>(r) + m.cols, out.begin() + r * m.cols);
}

}  // namespace

DepthFitNode::DepthFitNode(const DdsSettings& dds, const DepthFitConfig& config)
    : config_(config),
      participant_(dds, kService),
      map_writer_(participant_.make_writer<msg::DepthMap>()),
      health_(participant_, kService, 0, std::chrono::milliseconds(static_cast<int>(config.health_period_s * 1000))),
      core_(config) {
  keep_freed_sweep_memory();
  if (!config_.png_dir.empty()) std::filesystem::create_directories(config_.png_dir);
  fold_thread_ = std::thread([this] { fold(); });
  info_reader_ = participant_.make_reader<msg::SweepInfo>([this](const msg::SweepInfo& s) { on_sweep_info(s); });
  measure_reader_ =
      participant_.make_reader<msg::FocusMeasure>([this](const msg::FocusMeasure& m) { on_measure(m); });
  health_.set_state(msg::HEALTH_OK);
}

DepthFitNode::~DepthFitNode() {
  measure_reader_.reset();
  info_reader_.reset();
  {
    std::lock_guard lock(inbox_mutex_);
    stopping_ = true;
  }
  inbox_cv_.notify_all();
  if (fold_thread_.joinable()) fold_thread_.join();
}

void DepthFitNode::post(InboxItem item) {
  {
    std::unique_lock lock(inbox_mutex_);
    inbox_cv_.wait(lock, [&] { return stopping_ || inbox_.size() < kInboxCapacity; });
    if (stopping_) return;
    inbox_.push_back(std::move(item));
  }
  inbox_cv_.notify_all();
}

void DepthFitNode::on_sweep_info(const msg::SweepInfo& info) {
  health_.count_received();
  post(sweep_plan_from_sample(info));
}

cv::Mat DepthFitNode::spare_map() {
  std::lock_guard lock(inbox_mutex_);
  if (spare_maps_.empty()) return {};
  cv::Mat map = std::move(spare_maps_.back());
  spare_maps_.pop_back();
  return map;
}

void DepthFitNode::recycle(cv::Mat&& map) {
  // Only a buffer nothing else refers to: one the core keeps (a model fit's) comes back in SweepResult::spare_maps,
  // but a shared one would be overwritten under its holder.
  if (map.empty() || !map.u || map.u->refcount != 1) return;
  std::lock_guard lock(inbox_mutex_);
  if (spare_maps_.size() < kSpareMaps) spare_maps_.push_back(std::move(map));
}

void DepthFitNode::on_measure(const msg::FocusMeasure& m) {
  health_.count_received();
  try {
    PlaneMeasure pm;
    pm.fm = spare_map();
    plane_measure_from_sample(m, pm);
    post(std::move(pm));
  } catch (const InputError& e) {
    health_.error(e.what());
    log_printf(LogLevel::error, "depth_fit: rejected FocusMeasure: %s", e.what());
  }
}

void DepthFitNode::fold() {
  prefault_sweep_memory();
  for (;;) {
    InboxItem item;
    {
      std::unique_lock lock(inbox_mutex_);
      inbox_cv_.wait(lock, [&] { return stopping_ || !inbox_.empty(); });
      if (inbox_.empty()) return;
      item = std::move(inbox_.front());
      inbox_.pop_front();
    }
    inbox_cv_.notify_all();
    handle(item);
    if (auto* measure = std::get_if<PlaneMeasure>(&item)) recycle(std::move(measure->fm));
  }
}

void DepthFitNode::handle(InboxItem& item) {
  std::lock_guard lock(mutex_);
  try {
    if (const auto* plan = std::get_if<SweepPlanInfo>(&item)) {
      publish(core_.on_sweep_info(*plan, now()));
    } else {
      publish(core_.on_measure(std::move(std::get<PlaneMeasure>(item)), now()));  // its map handed over
    }
  } catch (const InputError& e) {
    health_.error(e.what());
    log_printf(LogLevel::error, "depth_fit: rejected %s: %s",
               std::holds_alternative<SweepPlanInfo>(item) ? "SweepInfo" : "FocusMeasure", e.what());
  }
  update_counters();
}

void DepthFitNode::update_counters() {
  // The methods' share of the maps and the refusals, in every heartbeat (ServiceHealth.counters).
  // Once per measure: the names are made once (two are past the short-string buffer).
  static const std::string kMapsBy[] = {"maps_" + depth_method_name(DepthMethod::heisenberg),
                                        "maps_" + depth_method_name(DepthMethod::model),
                                        "maps_" + depth_method_name(DepthMethod::gauss)};
  static const std::string kSweepsRefused = "sweeps_refused", kMeasuresDropped = "measures_dropped",
                           kFinishErrors = "finish_errors", kOverBudget = "measures_over_budget",
                           kHeldBytes = "held_bytes";
  const DepthFitCounters& c = core_.counters();
  for (DepthMethod m : {DepthMethod::heisenberg, DepthMethod::model, DepthMethod::gauss}) {
    health_.set_counter(kMapsBy[static_cast<int>(m)], c.sweeps_by_method[static_cast<int>(m)]);
  }
  health_.set_counter(kSweepsRefused, c.sweeps_refused);
  health_.set_counter(kMeasuresDropped, c.measures_dropped);
  health_.set_counter(kFinishErrors, c.finish_errors);
  health_.set_counter(kOverBudget, c.measures_over_budget);
  health_.set_counter(kHeldBytes, core_.held_bytes());
}

void DepthFitNode::publish(std::vector<SweepResult> results) {
  for (SweepResult& r : results) {
    for (cv::Mat& map : r.spare_maps) recycle(std::move(map));
    r.spare_maps.clear();
    const std::uint64_t stamp = stamp_now_ns();
    out_.stamp_ns(stamp);
    out_.sweep_id(r.sweep_id);
    out_.width(static_cast<std::uint32_t>(r.map.depth.cols));
    out_.height(static_cast<std::uint32_t>(r.map.depth.rows));
    out_.metric(r.map.metric);
    copy_mat(r.map.depth, out_.depth());
    copy_mat(r.map.confidence, out_.confidence());
    out_.coverage(r.map.coverage);
    out_.frames_used(static_cast<std::uint32_t>(r.frames_used));
    out_.frames_expected(static_cast<std::uint32_t>(r.frames_expected));
    out_.complete(r.complete);
    out_.missing_planes().assign(r.missing_planes.begin(), r.missing_planes.end());
    out_.method(depth_method_name(r.method));
    out_.latency_s(r.first_frame_stamp_ns == 0 ? 0.0 : stamp_seconds_between(r.first_frame_stamp_ns, stamp));
    if (map_writer_->publish(out_)) {
      health_.count_published();
    } else {
      health_.error("sweep " + std::to_string(r.sweep_id) + ": DepthMap not accepted by DDS");
    }
    if (!r.error.empty()) {
      health_.error(r.error);
      log_printf(LogLevel::error, "depth_fit: %s", r.error.c_str());
    }
    if (!r.complete) {
      log_printf(LogLevel::warn, "depth_fit: sweep %u incomplete (%s): %d of %d frames", r.sweep_id, r.reason.c_str(),
                 r.frames_used, r.frames_expected);
    }
    if (!config_.png_dir.empty() && !r.map.depth.empty() && png_queue_.size() < kMaxPngBacklog) {
      png_queue_.push_back(std::move(r));
    }
  }
}

void DepthFitNode::write_pngs() {
  for (;;) {
    SweepResult r;
    {
      std::lock_guard lock(mutex_);
      if (png_queue_.empty()) return;
      r = std::move(png_queue_.front());
      png_queue_.pop_front();
    }
    DepthColormapStyle style;
    style.metric = r.map.metric;
    char name[64];
    std::snprintf(name, sizeof name, "depth_%06u.png", r.sweep_id);
    try {
      write_image_atomically((std::filesystem::path(config_.png_dir) / name).string(),
                             render_depth_colormap(r.map.depth, style));
    } catch (const InputError& e) {
      health_.error(e.what());
    }
  }
}

void DepthFitNode::spin(const volatile std::sig_atomic_t& stop, WatchdogKicker& watchdog) {
  using Clock = DepthFitCore::Clock;
  while (stop == 0) {
    // A sweep's missing measures may be waiting in the inbox: time sweeps out only when it is empty, so a busy
    // depth_fit never gives up on measures it has received but not folded yet.
    bool idle = false;
    {
      std::lock_guard lock(inbox_mutex_);
      idle = inbox_.empty();
    }
    if (idle) {
      std::lock_guard lock(mutex_);
      publish(core_.on_timer(Clock::now()));
      update_counters();
    }
    write_pngs();
    // The kick comes from this loop, after write_pngs() took mutex_, which the fold thread holds while it folds and
    // finishes a sweep: a fold that hangs (or deadlocks) holds it and stops the kicks, and systemd restarts the
    // service after WatchdogSec. A separate kicking thread would keep a hung depth_fit alive.
    watchdog.alive();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard lock(mutex_);
  publish(core_.flush());  // what is in flight goes out marked incomplete, not silently dropped
}

}  // namespace focusdepth
