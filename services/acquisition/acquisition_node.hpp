#pragma once
// acquisition's node: owns the camera and the DDS entities, and runs AcquisitionCore on one thread. DDS callbacks
// only queue events (LensState, WorkerStatus, a worker's liveliness lost, lens_control's health); the thread feeds
// them to the core and
// performs the core's actions: SweepInfo, LensCommand, trigger + grab, FocalFrame to a worker, ServiceHealth.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <variant>

#include "acquisition_config.hpp"
#include "acquisition_core.hpp"
#include "camera/aravis_camera.hpp"
#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"

namespace focusdepth {

class AcquisitionNode {
 public:
  // Opens the camera (CameraError) and the DDS entities (DdsError).
  explicit AcquisitionNode(const AcquisitionConfig& config);
  ~AcquisitionNode();

  // Runs until every sweep asked for is done, or `stop` becomes true (the sweep in progress is then aborted and
  // reported). Returns 0, or 1 when a sweep was aborted.
  int run(const std::atomic<bool>& stop);

  const AcquisitionCounters& counters() const { return core_.counters(); }

 private:
  struct LivelinessLost {};
  struct LensHealth {  // lens_control's ServiceHealth: FAILED = the lens is gone
    bool ok = true;
    std::string why;
  };
  using Event = std::variant<LensReply, WorkerReport, LivelinessLost, LensHealth>;

  void push(Event e);
  void perform(const AcquisitionCore::Actions& actions);
  void publish_sweep_info(std::uint32_t sweep_id);
  void send_lens_command(const AcquisitionAction& a);
  GrabResult trigger_and_grab(const AcquisitionAction& a);
  void publish_frame(const AcquisitionAction& a);
  void report_sweep(const SweepReport& r);
  void error(const std::string& message);

  AcquisitionConfig config_;
  AcquisitionCore core_;
  AravisCamera camera_;
  DdsParticipant participant_;  // before every endpoint: destroyed after them
  HealthReporter health_;
  std::unique_ptr<Writer<msg::SweepInfo>> sweep_writer_;
  std::unique_ptr<Writer<msg::LensCommand>> lens_writer_;
  std::unique_ptr<Writer<msg::FocalFrame>> frame_writer_;
  std::unique_ptr<Reader<msg::LensState>> lens_reader_;
  std::unique_ptr<Reader<msg::WorkerStatus>> worker_reader_;
  std::unique_ptr<Reader<msg::ServiceHealth>> health_reader_;  // lens_control's: pause sweeps while it lost the lens

  std::mutex mutex_;  // guards events_
  std::condition_variable wake_;
  std::deque<Event> events_;
  std::atomic<int> alive_workers_{0};

  std::map<std::pair<std::uint32_t, int>, msg::FocalFrame> frames_;  // kept for resending, as the core says
  bool aborted_any_ = false;
};

}  // namespace focusdepth
