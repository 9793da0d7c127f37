#include "focus_measure/focus_measure_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "camera/focal_frame_codec.hpp"
#include "camera/frame_decoder.hpp"
#include "config/config_error.hpp"
#include "dds/stamp.hpp"
#include "dds/unaligned_field.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

constexpr const char* kService = "focus_measure";

std::string frame_label(std::uint32_t sweep_id, std::uint32_t plane_index) {
  return "sweep " + std::to_string(sweep_id) + " plane " + std::to_string(plane_index);
}

// A view into the loaned sample's pixels (valid while the loan is): decode_focal_frame's checks, plus the used
// size a sender claims, which must fit the fixed array.
cv::Mat decode_local_frame(const msg::FocalFrameLocal& f, const std::string& label) {
  try {
    if (f.pixel_bytes() > f.pixels().size()) {
      throw InputError("pixel_bytes " + std::to_string(f.pixel_bytes()) + " exceeds the sample's " +
                       std::to_string(f.pixels().size()));
    }
    return decode_frame(from_wire_encoding(f.encoding()), f.width(), f.height(), f.pixels().data(), f.pixel_bytes());
  } catch (const InputError& e) {
    throw InputError(label + ": " + e.what());
  }
}

}  // namespace

FocusMeasureNode::FocusMeasureNode(const DdsSettings& dds, std::uint32_t worker_id, const FocusWorkerConfig& config,
                                   const FocusMeasureParams& focus)
    : worker_id_(worker_id),
      config_(config),
      participant_(dds, std::string(kService) + "_" + std::to_string(worker_id)),
      measure_writer_(participant_.make_writer<msg::FocusMeasure>()),
      status_writer_(participant_.make_writer<msg::WorkerStatus>()),
      health_(participant_, kService, worker_id,
              std::chrono::milliseconds(static_cast<int>(config.health_period_s * 1000))),
      core_(focus) {
  if (dds.zero_copy) {
    local_ = std::make_unique<LocalFrameReceiver>(participant_, worker_id_, [this] {
      {
        std::lock_guard lock(mutex_);
        local_pending_ = true;
      }
      queue_cv_.notify_all();
    });
  }
  worker_ = std::thread([this] { work(); });
  ReaderOptions options;
  options.worker_id = worker_id_;
  frame_reader_ = participant_.make_reader<msg::FocalFrame>([this](const msg::FocalFrame& f) { on_frame(f); },
                                                            options);
  health_.set_state(msg::HEALTH_OK);
  publish_status();
}

FocusMeasureNode::~FocusMeasureNode() {
  frame_reader_.reset();  // no more frames
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  local_.reset();  // after the operator: its pending samples go with it (frames in flight: an incomplete sweep)
  const FocusWorkerCounters& c = core_.counters();
  log_printf(LogLevel::info, "focus_measure %u: %llu frames received, %llu processed, %llu rejected, %llu lost",
             worker_id_, static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.processed),
             static_cast<unsigned long long>(c.errors - c.lost), static_cast<unsigned long long>(c.lost));
  if (local_frames_ > 0 || local_torn_ > 0 || local_lost_ > 0) {
    log_printf(LogLevel::info,
               "focus_measure %u: %llu frames zero-copy (data sharing), %llu of them overwritten in use, %llu lost "
               "before taken",
               worker_id_, static_cast<unsigned long long>(local_frames_), static_cast<unsigned long long>(local_torn_),
               static_cast<unsigned long long>(local_lost_));
  }
}

void FocusMeasureNode::on_frame(const msg::FocalFrame& frame) {
  msg::FocalFrame copy;
  {
    std::unique_lock lock(mutex_);
    // A full queue holds the listener, and through reliable flow control the writer: frames wait, they are not lost.
    // (One listener at a time delivers, ReaderBase::deliver: the room seen here is still there below.)
    queue_cv_.wait(lock, [&] { return stopping_ || static_cast<int>(queue_.size()) < config_.queue_capacity; });
    if (stopping_) return;
    if (!spare_frames_.empty()) {
      copy = std::move(spare_frames_.back());
      spare_frames_.pop_back();
    }
  }
  copy = frame;  // into a spare frame's buffer (no allocation once warm), while the operator goes on
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(copy));
  }
  health_.count_received();
  queue_cv_.notify_all();
}

void FocusMeasureNode::work() {
  for (;;) {
    msg::FocalFrame frame;
    {
      std::unique_lock lock(mutex_);
      queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty() || local_pending_; });
      if (local_pending_ && !stopping_) {
        local_pending_ = false;
        lock.unlock();
        drain_local();
        continue;
      }
      if (queue_.empty()) return;  // stopping with nothing left
      frame = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    queue_cv_.notify_all();
    process(frame);
    busy_ = false;
    publish_status();
    std::lock_guard lock(mutex_);
    if (static_cast<int>(spare_frames_.size()) < config_.queue_capacity) spare_frames_.push_back(std::move(frame));
  }
}

template <class Decode>
bool FocusMeasureNode::measure(const FrameMeta& meta, const std::string& label, Decode&& decode) {
  std::optional<std::string> error;
  {
    std::lock_guard lock(core_mutex_);  // the operator runs on this thread only; the lock covers the counters
    try {
      const cv::Mat image = decode();  // a view into the frame, which outlives it
      // The map is made in the sample's own buffer: no copy between the measure and the message.
      const cv::Size size = core_.output_size(image.size());
      out_.values().resize(static_cast<std::size_t>(size.area()));
      cv::Mat fm(size, CV_32F, out_.values().data());
      error = core_.process(image, label, fm);
      if (!error && fm.data != reinterpret_cast<const uchar*>(out_.values().data())) {
        // A measure that made its map elsewhere (another size or type than asked): copied in, as before.
        out_.values().resize(fm.total());
        fm.copyTo(cv::Mat(fm.size(), CV_32F, out_.values().data()));
      }
      out_.width(static_cast<std::uint32_t>(fm.cols));
      out_.height(static_cast<std::uint32_t>(fm.rows));
    } catch (const InputError& e) {
      error = std::string(e.what());
      core_.count_error(*error);
    }
  }
  if (error) {
    log_printf(LogLevel::error, "focus_measure %u: rejected frame: %s", worker_id_, error->c_str());
    health_.error(*error);
    return false;
  }
  out_.sweep_id(meta.sweep_id);
  out_.plane_index(meta.plane_index);
  out_.frame_stamp_ns(meta.stamp_ns);
  out_.focus_distance_m(meta.focus_distance_m);
  return true;
}

void FocusMeasureNode::process(const msg::FocalFrame& frame) {
  const FrameMeta meta{frame.sweep_id(), frame.plane_index(), frame.stamp_ns(), frame.focus_distance_m()};
  const std::string label = frame_label(meta.sweep_id, meta.plane_index);
  if (measure(meta, label, [&] { return decode_focal_frame(frame); })) publish_measure(label);
}

void FocusMeasureNode::drain_local() {
  for (;;) {
    bool measured = false;
    FrameMeta meta;
    std::string label;
    busy_ = true;
    const std::optional<bool> intact = local_->take([&](const msg::FocalFrameLocal& f) {
      meta = FrameMeta{f.sweep_id(), f.plane_index(), load_unaligned<std::uint64_t>(f.stamp_ns()),
                       load_unaligned<double>(f.focus_distance_m())};
      label = frame_label(meta.sweep_id, meta.plane_index);
      health_.count_received();
      measured = measure(meta, label, [&] { return decode_local_frame(f, label); });
    });
    if (!intact) {
      busy_ = false;
      return;
    }
    ++local_frames_;
    count_local_loss(label);
    if (!*intact) {
      // The sender reused the slot while the operator read it (it ran a whole pool ahead): the measure may mix
      // two frames, so it is not sent, and the sweep ends incomplete at depth_fit, as for any lost frame.
      ++local_torn_;
      measured = false;
      const std::string why = label + ": zero-copy frame overwritten by its sender while in use; dropped";
      log_printf(LogLevel::error, "focus_measure %u: %s", worker_id_, why.c_str());
      health_.error(why);
    }
    if (measured) publish_measure(label);
    busy_ = false;
    publish_status();
  }
}

void FocusMeasureNode::count_local_loss(const std::string& label) {
  const std::uint64_t lost = local_->lost();
  if (lost == local_lost_) return;
  // Each a frame not measured, as a rejected one: in WorkerStatus.errors (so the source's count of frames in flight
  // stays right) and ServiceHealth; depth_fit's sweep ends incomplete.
  const std::uint64_t n = lost - local_lost_;
  local_lost_ = lost;
  const std::string why = std::to_string(n) + " zero-copy frame(s) before " + label +
                          " overwritten by the sender before this worker took them; lost";
  log_printf(LogLevel::error, "focus_measure %u: %s", worker_id_, why.c_str());
  {
    std::lock_guard lock(core_mutex_);
    core_.count_lost(n, why);
  }
  health_.error(why, n);
}

void FocusMeasureNode::publish_measure(const std::string& label) {
  out_.stamp_ns(stamp_now_ns());
  out_.worker_id(worker_id_);
  out_.stride(static_cast<std::uint32_t>(core_.stride()));
  if (measure_writer_->publish(out_)) {
    health_.count_published();
    // Backpressure: FocusMeasure's writer keeps its last history_depth samples only, so a depth_fit that falls that
    // far behind would lose measures. Every half history this worker waits for the acknowledgments, which holds it
    // (and, through WorkerStatus, the frame source) back instead; waiting after every sample would cost a heartbeat
    // period each time. The bound keeps a dead depth_fit from stopping the worker for good.
    if (++unacknowledged_ >= std::max(1, topic::kFocusMeasure.history_depth / 2)) {
      unacknowledged_ = 0;
      if (!measure_writer_->wait_for_acknowledgments(std::chrono::milliseconds(500))) {
        health_.error(label + ": FocusMeasure not acknowledged within 500 ms");
      }
    }
  } else {
    health_.error(label + ": FocusMeasure not accepted by DDS");
    log_printf(LogLevel::error, "focus_measure %u: %s: FocusMeasure not accepted by DDS", worker_id_, label.c_str());
  }
}

void FocusMeasureNode::publish_status() {
  msg::WorkerStatus s;
  s.worker_id(worker_id_);
  s.stamp_ns(stamp_now_ns());
  // Before mutex_: the local reader's listener holds that reader's lock while it takes mutex_ (the wake).
  std::uint64_t local_unread = 0;
  if (local_) {
    local_unread = local_->unread();
    local_->announce();
  }
  std::lock_guard lock(mutex_);  // also keeps the worker's and spin()'s publishing apart
  s.backlog(static_cast<std::uint32_t>(queue_.size() + local_unread + (busy_ ? 1 : 0)));
  {
    std::lock_guard core_lock(core_mutex_);  // always taken after mutex_
    s.processed(core_.counters().processed);
    s.errors(core_.counters().errors);
  }
  status_writer_->publish(s);
}

void FocusMeasureNode::spin(const volatile std::sig_atomic_t& stop) {
  using Clock = std::chrono::steady_clock;
  const auto status_period = std::chrono::duration<double>(config_.status_period_s);
  Clock::time_point next_status = Clock::now();
  while (stop == 0) {
    const Clock::time_point now = Clock::now();
    if (now >= next_status) {
      publish_status();
      next_status = now + std::chrono::duration_cast<Clock::duration>(status_period);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace focusdepth
