#pragma once
// focus_measure's DDS node: FocalFrame addressed to this worker (writer-side content filter) → a bounded queue →
// one operator thread → FocusMeasure; WorkerStatus for acquisition's balancing, ServiceHealth heartbeat.
// dds: zero_copy adds the worker's local FocalFrame topic (LocalFrameReceiver): the operator thread takes those
// frames in place in the sender's shared pool, without the queue's copy; the sequence topic stays for any sender
// that does not (yet) use it.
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
#include "dds/local_frame_receiver.hpp"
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
  // What a FocusMeasure needs of its frame, from either topic.
  struct FrameMeta {
    std::uint32_t sweep_id = 0, plane_index = 0;
    std::uint64_t stamp_ns = 0;
    double focus_distance_m = 0;
  };
  void process(const msg::FocalFrame& frame);
  void drain_local();                               // operator thread: every local frame there, measured in place
  void count_local_loss(const std::string& label);  // frames missing before `label` on the local topic
  // The measure into out_; false when the frame was rejected (counted and reported). `decode` gives the image.
  template <class Decode>
  bool measure(const FrameMeta& meta, const std::string& label, Decode&& decode);
  void publish_measure(const std::string& label);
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
  bool local_pending_ = false;  // the local reader has samples: the operator should take them
  // Guards core_ (the operator runs on the worker thread; publish_status reads the counters). Apart from mutex_ so
  // that the listener queues the next frame while the operator runs.
  std::mutex core_mutex_;
  FocusWorkerCore core_;
  std::atomic<bool> busy_{false};  // a frame is being computed (counts in the backlog)

  msg::FocusMeasure out_;   // reused: the map is large; the operator writes into its values
  int unacknowledged_ = 0;  // measures published since the last wait for acknowledgments (operator thread)
  std::uint64_t local_frames_ = 0, local_torn_ = 0;  // zero-copy frames taken, and overwritten in use (operator)
  std::uint64_t local_lost_ = 0;  // zero-copy frames the sender wrote but this worker never took (operator)
  std::thread worker_;
  std::unique_ptr<LocalFrameReceiver> local_;              // dds: zero_copy; taken by the operator thread
  std::unique_ptr<Reader<msg::FocalFrame>> frame_reader_;  // last: no callback before the rest exists
};

}  // namespace focusdepth
