#pragma once
// acquisition's node: owns the camera and the DDS entities, and runs AcquisitionCore on one thread. DDS callbacks
// only queue events (LensState, WorkerStatus, a worker's liveliness lost, lens_control's health); the thread feeds
// them to the core and
// performs the core's actions: SweepInfo, LensCommand, trigger + grab, FocalFrame to a worker, ServiceHealth.
// A camera that vanishes (AravisCamera::lost) is closed, reported (ServiceHealth FAILED with the reason, a stderr
// line, camera_losses), the core pauses sweeps, and the node reopens it with a doubling delay
// (camera reopen_period_ms .. reopen_max_period_ms); once it is open again sweeps resume. The camera's stream
// counters, summed over every opening, are in each ServiceHealth (HealthReporter::set_counter, "camera_*").
// acquisition.mode: continuous runs run_continuous() instead (acquisition_continuous.cpp): the same shape around
// ContinuousAcquisitionCore, with the camera free-running, and the same camera pause and reopen.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <variant>

#include "acquisition/acquisition_config.hpp"
#include "acquisition/acquisition_core.hpp"
#include "camera/aravis_camera.hpp"
#include "acquisition/continuous_acquisition_core.hpp"
#include "dds/health_reporter.hpp"
#include "dds/local_frame_sender.hpp"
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
  StreamCounters camera_counters() const;  // summed over every opening of the camera

 private:
  struct LivelinessLost {};
  struct LensHealth {  // lens_control's ServiceHealth: FAILED = the lens is gone
    bool ok = true;
    std::string why;
  };
  using Event = std::variant<LensReply, WorkerReport, LivelinessLost, LensHealth, TriangleState>;  // the last: continuous mode

  void wait_for_lens_control(const std::atomic<bool>& stop);
  // What the DDS callbacks queued, waiting until `until` for the first event.
  std::deque<Event> take_events(AcquisitionCore::Clock::time_point until);

  // Continuous mode (acquisition_continuous.cpp).
  int run_continuous(const std::atomic<bool>& stop);
  void take_continuous_events(AcquisitionCore::Clock::time_point until);  // then the core's tick
  void wait_for_camera();  // lost: reopen it when due, and wait for that or an event
  void grab_continuous();  // one frame of the free-running camera to the core
  // `frame`: the frame just given to the core (on_frame), for its keep_frame
  void perform(const ContinuousAcquisitionCore::Actions& actions, const GrabbedFrame* frame = nullptr);
  void request_triangle(std::uint32_t request);
  void keep_frame(std::uint64_t key, const GrabbedFrame& frame);
  void publish_sweep(const ContinuousSweep& sweep);

  void push(Event e);
  void handle(const Event& e);
  void perform(const AcquisitionCore::Actions& actions);
  void publish_sweep_info(std::uint32_t sweep_id);
  void send_lens_command(const AcquisitionAction& a);
  GrabResult trigger_and_grab(const AcquisitionAction& a);
  void publish_frame(const AcquisitionAction& a);
  // `f` to its worker: over the worker's local topic when dds: zero_copy and the worker showed it sees it, else
  // over the sequence topic. False when refused (the sequence writer's last_error says why).
  bool send_frame(const msg::FocalFrame& f);
  void log_zero_copy() const;  // the summary's zero-copy line (dds: zero_copy)
  void report_sweep(const SweepReport& r);
  void error(const std::string& message);
  // close it, pause sweeps (stepped: the core; continuous: the caller tells its core), schedule the first
  // reopen
  void camera_lost();
  // starts an attempt when due (on its own thread), or takes its result; true when the camera is open again (then
  // sweeps resume: stepped, the core is told; continuous, the caller's core)
  bool try_reopen_camera();
  void publish_camera_counters();

  AcquisitionConfig config_;
  AcquisitionCore core_;
  std::unique_ptr<AravisCamera> camera_;  // null while the camera is lost and not yet reopened
  DdsParticipant participant_;  // before every endpoint: destroyed after them
  HealthReporter health_;
  std::unique_ptr<Writer<msg::SweepInfo>> sweep_writer_;
  std::unique_ptr<Writer<msg::LensCommand>> lens_writer_;
  std::unique_ptr<Writer<msg::FocalFrame>> frame_writer_;
  std::unique_ptr<LocalFrameSender> local_frames_;  // dds: zero_copy
  std::unique_ptr<Reader<msg::LensState>> lens_reader_;
  std::unique_ptr<Reader<msg::WorkerStatus>> worker_reader_;
  std::unique_ptr<Reader<msg::ServiceHealth>> health_reader_;  // lens_control's: pause sweeps while it lost the lens

  std::mutex mutex_;  // guards events_
  std::condition_variable wake_;
  std::deque<Event> events_;
  std::atomic<int> alive_workers_{0};
  std::atomic<int> lens_writers_alive_{0};  // continuous mode: lens_control's LensState writer

  std::map<std::pair<std::uint32_t, int>, msg::FocalFrame> frames_;  // kept for resending, as the core says
  std::optional<ContinuousAcquisitionCore> continuous_;              // continuous mode's core
  std::map<std::uint64_t, msg::FocalFrame> kept_frames_;             // continuous: by the core's key, as it says
  bool camera_running_ = false;                                      // continuous: the core said start_camera
  bool aborted_any_ = false;

  using Clock = AcquisitionCore::Clock;
  StreamCounters closed_camera_counters_;  // of the cameras closed after a loss
  std::uint64_t camera_losses_ = 0, camera_reopens_ = 0, reopen_attempts_ = 0;
  Clock::time_point camera_lost_at_{}, next_reopen_at_{};
  int reopen_delay_ms_ = 0;
  std::future<std::unique_ptr<AravisCamera>> reopening_;  // an open in progress
};

}  // namespace focusdepth
