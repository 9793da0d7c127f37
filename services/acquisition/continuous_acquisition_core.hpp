#pragma once
// Continuous acquisition (acquisition.mode: continuous) with no DDS and no camera in it: events in (worker reports,
// a worker's liveliness lost, LensState as TriangleState, lens_control's health, the camera lost or back, a grabbed
// frame's stamps, a grab without a frame, the clock), actions out (LensCommand for the triangle, start the camera,
// keep a frame's pixels, a ramp's SweepInfo with its frames addressed to workers, report lines, errors, fail, done).
// The node performs the actions and tells back what DDS refused, so the rules — wait for the workers, then for the
// triangle's confirmation; one sweep per ramp, its frames near to far to the least loaded workers; a lens or camera
// loss aborts the ramp being collected (reported, never a sweep) and pauses — are tested with plain data.
//
// It owns ContinuousLink (the triangle asked for and kept running), the RampSweeper of the confirmed waveform (a new
// one per waveform), the WorkerPool and the run's counters. Frames are named by a key: a frame that joined the ramp
// being collected is kept by the node (keep_frame) until a sweep took it or the ramp is gone (forget_frames).
#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "acquisition/acquisition_params.hpp"
#include "acquisition/continuous_link.hpp"
#include "optics/two_lens_optics.hpp"
#include "acquisition/ramp_sweeper.hpp"
#include "workers/worker_pool.hpp"

namespace focusdepth {

// What continuous mode needs of the deployment besides AcquisitionParams.
struct ContinuousSetup {
  AcquisitionParams params;
  double low_dpt = 0, high_dpt = 0;  // the triangle's range: the sweep plan's focal powers
  double exposure_s = 0;
  double frame_rate_hz = 0;  // the free-running camera's (said in the start line only)
  TwoLensOptics optics;      // a frame's focal power → its focus distance
};

// A grabbed frame's stamps: its exposure start is the camera's stamp, or the host's arrival stamp minus the exposure
// (params.camera_stamp).
struct FrameStamps {
  std::uint64_t camera_ns = 0, system_ns = 0;
};

// One frame of a sweep, addressed: the kept frame `key` goes out as `plane_index` (1-based, near to far) to a worker.
struct AddressedFrame {
  std::uint64_t key = 0;
  std::uint32_t plane_index = 0;
  std::uint32_t worker_id = 0;
};

struct ContinuousSweep {
  std::uint32_t sweep_id = 0;
  std::vector<double> distance_m, power_dpt;  // per plane, near to far (SweepInfo)
  std::vector<AddressedFrame> frames;         // the kept frames that have a worker, in plane order
};

struct ContinuousAcquisitionAction {
  enum class Kind {
    request_triangle,  // request: publish LensCommand(drive TRIANGLE, low_dpt..high_dpt, period) with sweep_id = it
    start_camera,      // the triangle is confirmed (or the link paused meanwhile): the camera runs free from now on
    keep_frame,        // key: the frame just given joined a ramp: keep its pixels under key
    forget_frames,     // key: drop the kept frames with a key below it (UINT64_MAX: all)
    publish_sweep,     // sweep: SweepInfo, then its frames to their workers; then call on_sweep_published
    report,            // message: a line for stdout (a sweep sent, a ramp aborted)
    log,               // message: a line for stderr, after "acquisition: "
    error,             // message: count it and say it (ServiceHealth)
    fail,              // message: as error, and the run cannot go on (status 1)
    done,              // every sweep asked for is out
  };
  Kind kind = Kind::error;
  std::string message;
  std::uint32_t request = 0;
  std::uint64_t key = 0;
  ContinuousSweep sweep;
};

struct ContinuousAcquisitionCounters {
  std::uint64_t sweeps = 0, ramps_aborted = 0, frames_published = 0, no_worker = 0;
  std::uint64_t frames_grabbed = 0, grab_timeouts = 0, unused_paused = 0;
};

class ContinuousAcquisitionCore {
 public:
  using Clock = ContinuousLink::Clock;
  using Actions = std::vector<ContinuousAcquisitionAction>;
  enum class Phase { idle, waiting_workers, waiting_triangle, running };

  // Throws std::invalid_argument for params ContinuousLink refuses (RampSweeper's: at start_ramps). A range that
  // is none (a one-plane plan) is asked for as it is: lens_control refuses it, and the run fails with its reason.
  explicit ContinuousAcquisitionCore(ContinuousSetup setup);

  // Waits for min_workers, then asks for the triangle; start_camera once it is confirmed.
  Actions start(Clock::time_point now);
  Actions on_worker_report(const WorkerReport& r, Clock::time_point now);
  // A WorkerStatus writer lost its liveliness: workers silent for over two status periods are lost now.
  Actions on_worker_liveliness_lost(Clock::time_point now);
  Actions on_lens_state(const TriangleState& s, Clock::time_point now);
  // lens_control's health (FAILED: the lens is gone, `why` its last_error) or its process gone (`why` begins
  // "lens_control").
  Actions on_lens_health(bool ok, const std::string& why, Clock::time_point now);
  Actions on_camera_health(bool ok, const std::string& why, Clock::time_point now);
  // A frame from the free-running camera (drained while paused too: counted unused then).
  Actions on_frame(const FrameStamps& stamps, Clock::time_point now);
  void on_grab_timeout() { ++counters_.grab_timeouts; }
  // The node could not keep a keep_frame's pixels (it said why): the frame is not in any sweep.
  void on_frame_unkept(std::uint64_t key) { kept_.erase(key); }
  // After a publish_sweep: the planes whose FocalFrame DDS refused. Reports the sweep; done after the last.
  Actions on_sweep_published(std::uint32_t sweep_id, const std::vector<std::uint32_t>& refused_planes,
                             Clock::time_point now);
  // After each batch of events: the triangle request's timeout, silent workers, the start's next step.
  Actions tick(Clock::time_point now);
  // The end of the run: the ramp being collected is dropped (its frames counted in the summary as what they were).
  void finish();

  // When tick must be called next at the latest (nullopt: only events can change anything).
  std::optional<Clock::time_point> next_deadline() const { return link_.next_deadline(); }
  Phase phase() const { return phase_; }
  bool failed() const { return failed_; }
  // Failed, or every sweep asked for is out.
  bool finished() const;
  // The process's exit status: 1 when the run failed or a ramp was aborted.
  int exit_status() const { return failed_ || counters_.ramps_aborted > 0 ? 1 : 0; }
  // The end-of-run line (after "acquisition: "); the camera's losses and reopens are the node's.
  std::string summary(std::uint64_t camera_losses, std::uint64_t camera_reopens) const;

  const ContinuousSetup& setup() const { return setup_; }
  const ContinuousAcquisitionCounters& counters() const { return counters_; }
  const ContinuousLink& link() const { return link_; }
  const WorkerPool& workers() const { return workers_; }
  const std::optional<RampSweeper>& sweeper() const { return sweeper_; }

 private:
  void advance(Clock::time_point now, Actions& out);  // the start: workers, then the triangle, then the camera
  void perform_link(const ContinuousLink::Actions& link_actions, Actions& out);
  void start_ramps(Actions& out);
  void drop_sweeper(Actions& out);
  void publish_ramp(RampSweep ramp, Actions& out);
  void forget_unneeded(Actions& out);  // frames before the ramp being collected
  std::string start_line() const;

  ContinuousSetup setup_;
  ContinuousLink link_;
  WorkerPool workers_;
  std::optional<RampSweeper> sweeper_;  // on the confirmed waveform, while sweeping
  RampCounters ramp_totals_;            // of the sweepers before this one
  std::set<std::uint64_t> kept_;        // keys of the frames the node keeps
  std::uint64_t next_key_ = 0;
  std::uint32_t next_sweep_id_;
  Phase phase_ = Phase::idle;
  bool failed_ = false;
  ContinuousAcquisitionCounters counters_;
  std::optional<double> first_frame_s_, last_frame_s_;
  Clock::time_point last_sweep_end_{};
  struct InFlight {  // a publish_sweep the node has not answered yet
    std::uint32_t sweep_id = 0;
    RampSweep ramp;
    std::uint32_t addressed = 0;
  };
  std::optional<InFlight> in_flight_;
};

}  // namespace focusdepth
