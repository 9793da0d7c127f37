#include "acquisition/continuous_link.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace focusdepth {
namespace {

// What TriangleSweep would refuse, as a message; nullopt for a waveform it takes.
std::optional<std::string> triangle_problem(double low_dpt, double high_dpt, double period_s) {
  std::ostringstream why;
  if (!(std::isfinite(low_dpt) && std::isfinite(high_dpt) && low_dpt < high_dpt)) {
    why << "low_dpt " << low_dpt << " must be below high_dpt " << high_dpt << ", both finite";
  } else if (!(std::isfinite(period_s) && period_s > 0.0)) {
    why << "period_s " << period_s << " must be finite and positive";
  } else {
    return std::nullopt;
  }
  return why.str();
}

}  // namespace

ContinuousLink::ContinuousLink(int lens_timeout_ms, int lens_retries)
    : timeout_ms_(lens_timeout_ms), retries_(lens_retries) {
  if (timeout_ms_ <= 0) throw std::invalid_argument("ContinuousLink: lens_timeout_ms > 0");
  if (retries_ < 0) throw std::invalid_argument("ContinuousLink: lens_retries >= 0");
}

ContinuousLink::Actions ContinuousLink::start(Clock::time_point now) {
  Actions out;
  started_ = true;
  started_at_ = now;
  if (!lens_ok_) {  // lens_control had lost the lens before the run: wait for it rather than be refused
    ++counters_.lens_pauses;
    paused_ = true;
    paused_at_ = now;
    phase_ = Phase::paused_for_lens;
    out.push_back({ContinuousAction::Kind::paused, "lens lost (" + lens_why_ + "), sweeps paused"});
    return out;
  }
  request(now, out);
  return out;
}

void ContinuousLink::request(Clock::time_point now, Actions& out) {
  ++request_;
  ++attempts_;
  ++counters_.triangle_requests;
  request_deadline_ = now + std::chrono::milliseconds(timeout_ms_);
  phase_ = Phase::requesting;
  out.push_back({ContinuousAction::Kind::request_triangle, "", request_});
}

void ContinuousLink::leave_sweeping(const std::string& why, Actions& out) {
  if (phase_ != Phase::sweeping) return;
  ++counters_.ramps_aborted;
  out.push_back({ContinuousAction::Kind::abort_ramp, why});
}

void ContinuousLink::settle_phase(Clock::time_point now, Actions& out) {
  if (!lens_ok_) {
    phase_ = Phase::paused_for_lens;
  } else if (!camera_ok_) {
    phase_ = Phase::paused_for_camera;
  } else if (wave_) {
    phase_ = Phase::sweeping;
    out.push_back({ContinuousAction::Kind::start_ramps, ""});
    if (paused_) {
      std::ostringstream line;
      line << "sweeps resume (paused " << std::fixed << std::setprecision(3)
           << std::chrono::duration<double>(now - paused_at_).count() << " s)";
      out.push_back({ContinuousAction::Kind::resumed, line.str()});
      paused_ = false;
    }
  } else if (phase_ != Phase::requesting) {
    attempts_ = 0;
    request(now, out);
  }
}

ContinuousLink::Actions ContinuousLink::on_lens_state(const TriangleState& s, Clock::time_point now) {
  Actions out;
  if (!started_) return out;
  // A LensState that says the triangle runs but gives a waveform no lens can run (low >= high, a non-finite or
  // non-positive period) is a refusal, not a wave to sweep by: it comes from a broken or foreign lens_control.
  std::optional<std::string> malformed;
  if (s.status_ok && s.triangle) {
    malformed = triangle_problem(s.low_dpt, s.high_dpt, s.period_s);
    if (malformed) ++counters_.malformed_lens_states;
  }
  const bool running = s.status_ok && s.triangle && !malformed;
  const std::string message = malformed ? "malformed triangle in LensState: " + *malformed : s.message;
  if (s.request == request_ && s.request != 0 && phase_ != Phase::sweeping && !wave_) {
    // The answer to the request outstanding (perhaps arriving while the camera is away: the wave is kept); one
    // arriving while the lens is away was overtaken by the loss.
    if (!lens_ok_) return out;
    if (running) {
      wave_ = TriangleSweep(s.low_dpt, s.high_dpt, s.period_s, static_cast<double>(s.origin_ns) * 1e-9);
      ever_confirmed_ = true;
      attempts_ = 0;
      if (phase_ == Phase::requesting) settle_phase(now, out);
    } else if (!ever_confirmed_ && counters_.lens_pauses == 0) {
      out.push_back({ContinuousAction::Kind::fail, "lens: triangle refused: " + message});
    } else {
      out.push_back({ContinuousAction::Kind::error, "lens: triangle refused (asking again): " + message});
    }
    return out;
  }
  if (running || !wave_ || (s.request != 0 && s.request != request_)) return out;
  // The confirmed triangle runs no more (lens_control reconnected, or the lens failed a command): ask again.
  ++counters_.triangle_ended;
  wave_.reset();
  const std::string why = "the triangle ended (" + (message.empty() ? std::string("drive no longer triangle") : message) + ")";
  if (phase_ == Phase::sweeping) {
    leave_sweeping(why, out);
    if (!paused_) {
      paused_ = true;
      paused_at_ = now;
    }
    out.push_back({ContinuousAction::Kind::paused, why + ", asking for it again"});
    attempts_ = 0;
    request(now, out);
  }
  return out;
}

ContinuousLink::Actions ContinuousLink::on_lens_health(bool ok, const std::string& why, Clock::time_point now) {
  Actions out;
  if (ok == lens_ok_) return out;
  lens_ok_ = ok;
  lens_why_ = why;
  if (!started_) return out;  // start() pauses at once if the lens is still away
  if (!ok) {
    ++counters_.lens_pauses;
    leave_sweeping("lens lost: " + why, out);
    wave_.reset();  // when the lens is back it is in focal-power mode: the triangle is asked for again
    if (!paused_) {
      paused_ = true;
      paused_at_ = now;
    }
    out.push_back({ContinuousAction::Kind::paused, "lens lost (" + why + "), sweeps paused"});
    phase_ = Phase::paused_for_lens;
    return out;
  }
  settle_phase(now, out);
  return out;
}

ContinuousLink::Actions ContinuousLink::on_camera_health(bool ok, const std::string& why, Clock::time_point now) {
  Actions out;
  if (!started_ || ok == camera_ok_) return out;
  camera_ok_ = ok;
  if (!ok) {
    ++counters_.camera_pauses;
    leave_sweeping("camera lost: " + why, out);
    if (!paused_) {
      paused_ = true;
      paused_at_ = now;
    }
    out.push_back({ContinuousAction::Kind::paused, "camera lost (" + why + "), sweeps paused"});
    if (lens_ok_) phase_ = Phase::paused_for_camera;  // a request outstanding is still answered (wave kept)
    return out;
  }
  settle_phase(now, out);
  return out;
}

ContinuousLink::Actions ContinuousLink::tick(Clock::time_point now) {
  Actions out;
  // Before start() nothing was asked: no deadline (acquisition ticks while it waits for its workers).
  if (!started_ || phase_ != Phase::requesting || now < request_deadline_) return out;
  const std::string what = "no LensState for the triangle within " + std::to_string(timeout_ms_) + " ms";
  // At the start, silence is retried for kStartPatience too: a LensCommand (volatile) sent before lens_control's
  // reader has matched acquisition's writer is lost, and discovery can take that long on a loaded machine.
  // The patience is counted in requests sent as well as in time: a loop that did not run for a while (a starved
  // process on loaded cores) has not asked, and must not fail for lens_control's silence it never tested.
  if (!ever_confirmed_ && counters_.lens_pauses == 0 && attempts_ >= start_attempts() &&
      now - started_at_ >= kStartPatience) {
    out.push_back({ContinuousAction::Kind::fail,
                   "lens: " + what + " (" + std::to_string(attempts_) + " request(s))"});
    return out;
  }
  out.push_back({ContinuousAction::Kind::error, "lens: " + what + ", asking again"});
  request(now, out);
  return out;
}

int ContinuousLink::start_attempts() const {
  const auto per_timeout = std::chrono::milliseconds(timeout_ms_);
  const auto in_patience = static_cast<int>(
      (std::chrono::milliseconds(kStartPatience) + per_timeout - std::chrono::milliseconds(1)) / per_timeout);
  return std::max(retries_ + 1, in_patience);
}

std::optional<ContinuousLink::Clock::time_point> ContinuousLink::next_deadline() const {
  if (started_ && phase_ == Phase::requesting) return request_deadline_;
  return std::nullopt;
}

}  // namespace focusdepth
