#pragma once
// depth_fit's DDS node: SweepInfo + FocusMeasure → DepthFitCore → DepthMap (and optionally a colour PNG per sweep);
// a periodic check finishes timed-out sweeps; ServiceHealth heartbeat. The DDS listeners only copy samples into an
// inbox: folding and finishing a sweep (milliseconds) on the listener thread would let the reader's keep-last
// history overflow in a burst and lose measures.
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <variant>
#include <vector>

#include <focusdepth.h>

#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "depth_fit/depth_fit_core.hpp"
#include "program/watchdog_kicker.hpp"

namespace focusdepth {

class DepthFitNode {
 public:
  DepthFitNode(const DdsSettings& dds, const DepthFitConfig& config);
  ~DepthFitNode();
  DepthFitNode(const DepthFitNode&) = delete;
  DepthFitNode& operator=(const DepthFitNode&) = delete;

  // Checks sweep timeouts and writes PNGs until `stop` becomes non-zero; every pass tells `watchdog` it is alive
  // (systemd's WatchdogSec: a pass that hangs, e.g. on mutex_ held by a stuck fold, stops the kicks).
  void spin(const volatile std::sig_atomic_t& stop, WatchdogKicker& watchdog);

 private:
  using InboxItem = std::variant<SweepPlanInfo, PlaneMeasure>;
  void on_sweep_info(const msg::SweepInfo& info);  // listener threads: copy into the inbox
  void on_measure(const msg::FocusMeasure& m);
  void post(InboxItem item);
  void fold();                                     // the inbox's consumer thread
  void handle(InboxItem& item);
  cv::Mat spare_map();                             // a map buffer the core is done with, or an empty Mat
  void recycle(cv::Mat&& map);                     // after handle(): keep the buffer for a later measure
  void publish(std::vector<SweepResult> results);  // called with mutex_ held
  void update_counters();                          // called with mutex_ held
  void write_pngs();

  DepthFitConfig config_;
  DdsParticipant participant_;  // first: destroyed last
  std::unique_ptr<Writer<msg::DepthMap>> map_writer_;
  HealthReporter health_;

  std::mutex mutex_;  // guards everything below: the readers' listeners may run on different threads
  DepthFitCore core_;
  msg::DepthMap out_;                 // reused: large
  std::deque<SweepResult> png_queue_;  // written by spin(), off the latency path

  std::mutex inbox_mutex_;  // guards inbox_ and stopping_
  std::condition_variable inbox_cv_;
  std::deque<InboxItem> inbox_;
  std::vector<cv::Mat> spare_maps_;  // buffers of folded measures, reused (a fresh 300 KB map costs page faults)
  bool stopping_ = false;
  std::thread fold_thread_;

  std::unique_ptr<Reader<msg::SweepInfo>> info_reader_;  // last: no callback before the rest exists
  std::unique_ptr<Reader<msg::FocusMeasure>> measure_reader_;
};

}  // namespace focusdepth
