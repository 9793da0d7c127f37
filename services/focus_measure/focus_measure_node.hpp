#pragma once
// focus_measure's DDS node: FocalFrame addressed to this worker (writer-side content filter) → a bounded queue →
// one operator thread → FocusMeasure; WorkerStatus for acquisition's balancing, ServiceHealth heartbeat.
#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <focusdepth.h>

#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "focus_measure/focus_measure_core.hpp"

namespace focusdepth {

class FocusMeasureNode {
 public:
  FocusMeasureNode(const DdsSettings& dds, std::uint32_t worker_id, const FocusWorkerConfig& config,
                   const FocusMeasureParams& focus);
  ~FocusMeasureNode();
  FocusMeasureNode(const FocusMeasureNode&) = delete;
  FocusMeasureNode& operator=(const FocusMeasureNode&) = delete;

  // Publishes WorkerStatus periodically until `stop` becomes non-zero (a signal handler's flag).
  void spin(const volatile std::sig_atomic_t& stop);

 private:
  void on_frame(const msg::FocalFrame& frame);  // listener thread: queue a copy (blocks while the queue is full)
  void work();                                   // operator thread
  void process(const msg::FocalFrame& frame);
  void publish_status();

  std::uint32_t worker_id_;
  FocusWorkerConfig config_;
  DdsParticipant participant_;  // first: entities below are destroyed before it
  std::unique_ptr<Writer<msg::FocusMeasure>> measure_writer_;
  std::unique_ptr<Writer<msg::WorkerStatus>> status_writer_;
  HealthReporter health_;

  std::mutex mutex_;  // guards queue_, spare_frames_, stopping_
  std::condition_variable queue_cv_;
  std::deque<msg::FocalFrame> queue_;
  std::vector<msg::FocalFrame> spare_frames_;  // frames done with, whose pixel buffers the next copies reuse
  bool stopping_ = false;
  // Guards core_ (the operator runs on the worker thread; publish_status reads the counters). Apart from mutex_ so
  // that the listener queues the next frame while the operator runs.
  std::mutex core_mutex_;
  FocusWorkerCore core_;
  std::atomic<bool> busy_{false};  // a frame is being computed (counts in the backlog)

  msg::FocusMeasure out_;   // reused: the map is large; the operator writes into its values
  int unacknowledged_ = 0;  // measures published since the last wait for acknowledgments (operator thread)
  std::thread worker_;
  std::unique_ptr<Reader<msg::FocalFrame>> frame_reader_;  // last: no callback before the rest exists
};

}  // namespace focusdepth
