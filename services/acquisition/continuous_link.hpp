#pragma once
// Continuous sweep, what keeps it running: the triangle asked of lens_control and confirmed, the lens's health
// (lens_control's ServiceHealth) and the camera's. Sweeps are taken (a RampSweeper fed) only while the triangle is
// confirmed running, the lens is present and the camera open. A loss of either aborts the ramp being collected
// (reported incomplete, never a sweep) and pauses; when the lens is back the triangle is asked for again (a
// reconnect leaves the Lens Driver in focal-power mode: the old waveform runs no more), when the camera is back the
// running waveform is used again. A LensState saying the triangle is not running (lens_control re-announces after a
// reconnect; any other drive or a failed status) while sweeping is the same: abort, ask again. Pure: the node
// performs the actions (LensCommand, RampSweeper reset, reports).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lens/triangle_sweep.hpp"

namespace focusdepth {

// A LensState as continuous mode reads it.
struct TriangleState {
  std::uint32_t request = 0;  // the LensCommand's sweep_id it answers (0: none, an announcement)
  bool status_ok = false;     // LENS_OK
  bool triangle = false;      // drive == LENS_DRIVE_TRIANGLE: the waveform below runs
  std::string message;
  std::uint64_t origin_ns = 0;
  double low_dpt = 0, high_dpt = 0, period_s = 0;
};

struct ContinuousAction {
  enum class Kind {
    request_triangle,  // publish LensCommand(drive TRIANGLE, low, high, period) with sweep_id = request
    start_ramps,       // a new RampSweeper on wave(): frames are taken from now on
    abort_ramp,        // the ramp being collected is dropped and reported incomplete (message: why)
    paused,            // message: why (a line for the log)
    resumed,           // message: after how long
    error,             // message
    fail,              // the run cannot go on (the triangle refused at the start, or never confirmed): status 1
  };
  Kind kind;
  std::string message;
  std::uint32_t request = 0;
};

struct ContinuousCounters {
  std::uint64_t triangle_requests = 0, lens_pauses = 0, camera_pauses = 0, triangle_ended = 0, ramps_aborted = 0;
  std::uint64_t malformed_lens_states = 0;  // said the triangle runs, with a waveform no lens runs (a refusal)
};

class ContinuousLink {
 public:
  using Clock = std::chrono::steady_clock;
  using Actions = std::vector<ContinuousAction>;
  enum class Phase { requesting, sweeping, paused_for_lens, paused_for_camera };

  // lens_timeout_ms > 0: how long a request waits for its LensState; at the start unanswered requests are resent
  // (at least lens_retries times, and for kStartPatience: as many requests as fit in it, however late the ticks
  // come), then fail; after a pause requests go on every lens_timeout_ms until one is confirmed.
  static constexpr std::chrono::seconds kStartPatience{10};
  ContinuousLink(int lens_timeout_ms, int lens_retries);

  // The first request; none while the lens is lost (health told before the start): paused_for_lens then.
  Actions start(Clock::time_point now);
  Actions on_lens_state(const TriangleState& s, Clock::time_point now);
  Actions on_lens_health(bool ok, const std::string& why, Clock::time_point now);
  Actions on_camera_health(bool ok, const std::string& why, Clock::time_point now);
  Actions tick(Clock::time_point now);  // a request's timeout; nothing before start()

  Phase phase() const { return phase_; }
  bool sweeping() const { return phase_ == Phase::sweeping; }
  const std::optional<TriangleSweep>& wave() const { return wave_; }  // the confirmed waveform, if running
  std::optional<Clock::time_point> next_deadline() const;
  const ContinuousCounters& counters() const { return counters_; }

 private:
  void request(Clock::time_point now, Actions& out);
  int start_attempts() const;  // requests the start's silence must have gone unanswered before the run fails
  void leave_sweeping(const std::string& why, Actions& out);
  void settle_phase(Clock::time_point now, Actions& out);  // after a health change: pause or go on

  int timeout_ms_, retries_;
  Phase phase_ = Phase::requesting;
  bool started_ = false, ever_confirmed_ = false;
  bool lens_ok_ = true, camera_ok_ = true;
  std::string lens_why_;
  bool paused_ = false;
  Clock::time_point paused_at_{}, started_at_{};
  std::uint32_t request_ = 0;
  int attempts_ = 0;
  Clock::time_point request_deadline_{};
  std::optional<TriangleSweep> wave_;
  ContinuousCounters counters_;
};

}  // namespace focusdepth
