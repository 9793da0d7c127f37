#include "focus_measure/focus_measure_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "camera/focal_frame_codec.hpp"
#include "config/config_error.hpp"
#include "dds/stamp.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

constexpr const char* kService = "focus_measure";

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
  const FocusWorkerCounters& c = core_.counters();
  log_printf(LogLevel::info, "focus_measure %u: %llu frames received, %llu processed, %llu rejected", worker_id_,
             static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.processed),
             static_cast<unsigned long long>(c.errors));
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
      queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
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

void FocusMeasureNode::process(const msg::FocalFrame& frame) {
  const std::string label = "sweep " + std::to_string(frame.sweep_id()) + " plane " +
                            std::to_string(frame.plane_index());
  std::optional<std::string> error;
  cv::Mat fm;
  {
    std::lock_guard lock(core_mutex_);  // the operator runs on this thread only; the lock covers the counters
    try {
      const cv::Mat image = decode_focal_frame(frame);  // a view into `frame`, which outlives it
      // The map is made in the sample's own buffer: no copy between the measure and the message.
      const cv::Size size = core_.output_size(image.size());
      out_.values().resize(static_cast<std::size_t>(size.area()));
      fm = cv::Mat(size, CV_32F, out_.values().data());
      error = core_.process(image, label, fm);
      if (!error && fm.data != reinterpret_cast<const uchar*>(out_.values().data())) {
        // A measure that made its map elsewhere (another size or type than asked): copied in, as before.
        out_.values().resize(fm.total());
        fm.copyTo(cv::Mat(fm.size(), CV_32F, out_.values().data()));
      }
    } catch (const InputError& e) {
      error = std::string(e.what());
      core_.count_error(*error);
    }
  }
  if (error) {
    log_printf(LogLevel::error, "focus_measure %u: rejected frame: %s", worker_id_, error->c_str());
    health_.error(*error);
    return;
  }
  out_.stamp_ns(stamp_now_ns());
  out_.sweep_id(frame.sweep_id());
  out_.plane_index(frame.plane_index());
  out_.worker_id(worker_id_);
  out_.frame_stamp_ns(frame.stamp_ns());
  out_.focus_distance_m(frame.focus_distance_m());
  out_.width(static_cast<std::uint32_t>(fm.cols));
  out_.height(static_cast<std::uint32_t>(fm.rows));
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
  std::lock_guard lock(mutex_);  // also keeps the worker's and spin()'s publishing apart
  s.backlog(static_cast<std::uint32_t>(queue_.size() + (busy_ ? 1 : 0)));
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
