#pragma once
// The sweep state machine of acquisition, with no DDS and no camera in it: events in (LensState replies, grab
// results, WorkerStatus reports, a worker lost, the clock), actions out (publish SweepInfo, send a LensCommand,
// trigger and grab, publish a frame to a worker, a sweep finished). The node performs the actions and feeds back the
// results, so every rule here — waiting for the lens, retries and timeouts, worker choice, resending the frames of a
// vanished worker — is tested with plain data.
//
// One sweep: SweepInfo, then for each plane: LensCommand → the matching LensState (same sweep and plane, LENS_OK,
// settled, applied power within tolerance) → trigger and grab → the frame to the least loaded live worker.
// A lens that does not answer in time gets the command again (lens_retries), then the sweep is aborted; a lens that
// reports an error aborts it at once; a trigger that brings no frame is repeated (grab_retries), then the sweep is
// aborted. An aborted sweep is reported (sweep_finished with aborted = true, and an error); the frames it did publish
// stay published, so depth_fit reports that sweep incomplete with the missing planes.
// When lens_control reports the lens lost (ServiceHealth FAILED), the sweep in progress is aborted and no new one
// starts (phase paused_for_lens) until it reports the lens back: an unplugged lens pauses sweeps, it does not use
// them up. A camera that vanishes (the node sees it: control lost, a failed trigger, grabs in a row without a
// frame) is handled the same way (phase paused_for_camera): the sweep in progress is aborted, so never reported
// complete, and sweeps resume once the node has reopened the camera.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acquisition/acquisition_params.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "workers/worker_pool.hpp"

namespace focusdepth {

// A LensState, reduced to what the sequencing needs.
struct LensReply {
  std::uint32_t sweep_id = 0;
  std::uint32_t plane_index = 0;
  bool ok = false;  // LENS_OK
  bool settled = false;
  double applied_power_dpt = 0;
  std::string message;  // the lens's error message when not ok
};

// What the camera gave for one trigger.
struct GrabResult {
  bool frame = false;               // false: no frame within the camera's timeout (late or lost)
  std::uint64_t frame_id = 0;
  std::uint64_t dropped_before = 0;  // frame-id gap before it (frames the camera sent that never arrived)
};

struct SweepReport {
  std::uint32_t sweep_id = 0;
  int planes = 0;            // in the plan
  int frames = 0;            // grabbed and handed to workers (or kept for one)
  bool aborted = false;
  std::string reason;        // why it was aborted
  double duration_s = 0;     // SweepInfo → last frame (or abort)
  double lens_s = 0;         // of which waiting for the lens (LensCommand → settled LensState), summed over planes
  double camera_s = 0;       // and triggering + grabbing (settled LensState → frame), summed over planes
};

struct AcquisitionAction {
  enum class Kind {
    publish_sweep_info,  // sweep_id (the plan is plan())
    send_lens_command,   // sweep_id, plane_index, power_dpt
    trigger_and_grab,    // sweep_id, plane_index: trigger the camera, grab, call on_grab
    publish_frame,       // sweep_id, plane_index, worker_id, resend: publish the frame of that plane to that worker
    forget_sweep,        // sweep_id: its frames will not be resent any more; drop them
    sweep_finished,      // report
    error,               // message: count it and say it (ServiceHealth)
    finished,            // every sweep asked for is done
  };
  Kind kind = Kind::error;
  std::uint32_t sweep_id = 0;
  int plane_index = 0;
  double power_dpt = 0;
  std::uint32_t worker_id = 0;
  bool resend = false;
  std::string message;
  SweepReport report;
};

struct AcquisitionCounters {
  std::uint64_t sweeps_started = 0, sweeps_completed = 0, sweeps_aborted = 0;
  std::uint64_t lens_commands = 0, lens_timeouts = 0, lens_errors = 0, stale_lens_states = 0;
  std::uint64_t frames_grabbed = 0, grab_timeouts = 0, camera_dropped = 0;
  std::uint64_t frames_published = 0, frames_resent = 0, frames_lost = 0, frames_waiting = 0;
  std::uint64_t frames_refused = 0;  // publishes DDS did not take (each sent again)
  std::uint64_t workers_joined = 0, workers_lost = 0;
  std::uint64_t lens_pauses = 0;  // times sweeps were paused because lens_control lost the lens
  std::uint64_t camera_pauses = 0;  // times sweeps were paused because the camera vanished
};

class AcquisitionCore {
 public:
  using Clock = std::chrono::steady_clock;
  using Actions = std::vector<AcquisitionAction>;
  enum class Phase {
    idle, waiting_workers, waiting_lens, grabbing, between_sweeps, paused_for_lens, paused_for_camera, finished
  };

  // Throws std::invalid_argument for an empty plan.
  AcquisitionCore(AcquisitionParams params, FocalSweepPlan plan);

  Actions start(Clock::time_point now);
  Actions on_lens_state(const LensReply& reply, Clock::time_point now);
  Actions on_grab(const GrabResult& grab, Clock::time_point now);
  Actions on_worker_status(const WorkerReport& report, Clock::time_point now);
  Actions on_worker_lost(std::uint32_t worker_id, Clock::time_point now);
  // DDS said a WorkerStatus writer lost its liveliness without saying whose: workers silent for over two status
  // periods are taken as lost now, instead of after worker_timeout_ms.
  Actions on_worker_liveliness_lost(Clock::time_point now);
  // lens_control's health: lens_ok false (FAILED) pauses sweeps, true resumes them; repeats change nothing.
  Actions on_lens_health(bool lens_ok, const std::string& why, Clock::time_point now);
  // The camera vanished (camera_ok false: the sweep in progress is aborted, none starts) or is open again (sweeps
  // resume); repeats change nothing. Instead of on_grab when a grab found the camera gone.
  Actions on_camera_health(bool camera_ok, const std::string& why, Clock::time_point now);
  // DDS did not take a frame a publish_frame action sent (the writer refused it: history full, a blocked write):
  // the frame is not with its worker, so it is marked waiting and sent again, to the least-loaded worker, by the
  // tick kResendDelay later (not at once: a refusal is the writer being full). Unknown or waiting frames: nothing.
  static constexpr std::chrono::milliseconds kResendDelay{20};
  Actions on_frame_refused(std::uint32_t sweep_id, int plane_index, Clock::time_point now);
  Actions tick(Clock::time_point now);  // timeouts: lens, workers' silence, the next sweep's start, resends
  Actions stop(Clock::time_point now);  // aborts a sweep in progress; no further sweeps

  // When tick must be called next at the latest (nullopt: only events can change anything).
  std::optional<Clock::time_point> next_deadline() const;

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::finished; }
  // Finished, and every frame is with a worker that has reported it has nothing left (load 0) since: the run can
  // end without losing a frame to a worker that dies now. Until then, tick still resends a lost worker's frames.
  bool drained() const;
  std::uint32_t sweep_id() const { return sweep_id_; }
  int plane_index() const;  // 1-based plane in progress, 0 when none
  const FocalSweepPlan& plan() const { return plan_; }
  const AcquisitionParams& params() const { return params_; }
  const AcquisitionCounters& counters() const { return counters_; }
  const WorkerPool& workers() const { return workers_; }
  // The worker a frame went to (nullopt: waiting for a worker, or not grabbed / forgotten).
  std::optional<std::uint32_t> frame_worker(std::uint32_t sweep_id, int plane_index) const;

 private:
  using FrameKey = std::pair<std::uint32_t, int>;  // sweep id, plane index

  void try_begin_sweep(Clock::time_point now, Actions& out);
  void command_lens(Clock::time_point now, Actions& out);
  void trigger(Actions& out);
  void deliver(FrameKey key, bool resend, Actions& out);
  void deliver_waiting(Actions& out);
  void next_plane(Clock::time_point now, Actions& out);
  void finish_sweep(Clock::time_point now, bool aborted, const std::string& reason, Actions& out);
  void abort_sweep(Clock::time_point now, const std::string& reason, Actions& out);
  void lose_worker(std::uint32_t worker_id, const std::string& why, Actions& out);
  const FocalPlane& plane() const { return plan_.planes[plane_pos_]; }
  std::string where() const;  // "sweep S plane P"

  AcquisitionParams params_;
  FocalSweepPlan plan_;
  WorkerPool workers_;
  AcquisitionCounters counters_;
  Phase phase_ = Phase::idle;
  std::uint32_t sweep_id_ = 0;         // the sweep in progress or last run
  std::uint32_t next_sweep_id_;
  int sweeps_done_ = 0;
  bool stopping_ = false;
  bool lens_down_ = false;             // lens_control says the lens is gone: no sweep starts
  bool camera_down_ = false;           // the camera vanished: no sweep starts
  std::size_t plane_pos_ = 0;          // 0-based into plan_.planes
  int lens_attempts_ = 0, grab_attempts_ = 0, frames_this_sweep_ = 0;
  Clock::time_point lens_deadline_{}, sweep_started_{}, next_sweep_at_{};
  Clock::time_point lens_commanded_at_{}, triggered_at_{};
  std::optional<Clock::time_point> resend_at_;  // frames DDS refused are sent again from then
  double lens_s_ = 0, camera_s_ = 0;
  std::map<FrameKey, std::optional<std::uint32_t>> ledger_;  // frames of the retained sweeps → their worker
  std::deque<std::uint32_t> retained_;                        // sweep ids whose frames are kept, oldest first
};

}  // namespace focusdepth
