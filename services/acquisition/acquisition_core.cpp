#include "acquisition/acquisition_core.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace focusdepth {
namespace {

using Kind = AcquisitionAction::Kind;

AcquisitionAction action(Kind kind, std::uint32_t sweep_id = 0, int plane_index = 0) {
  AcquisitionAction a;
  a.kind = kind;
  a.sweep_id = sweep_id;
  a.plane_index = plane_index;
  return a;
}

AcquisitionAction error(std::string message) {
  AcquisitionAction a;
  a.kind = Kind::error;
  a.message = std::move(message);
  return a;
}

std::chrono::milliseconds ms(int n) { return std::chrono::milliseconds(n); }

}  // namespace

AcquisitionCore::AcquisitionCore(AcquisitionParams params, FocalSweepPlan plan)
    : params_(params), plan_(std::move(plan)), next_sweep_id_(params.first_sweep_id) {
  if (plan_.planes.empty()) throw std::invalid_argument("acquisition: the sweep plan has no planes");
}

int AcquisitionCore::plane_index() const {
  return (phase_ == Phase::waiting_lens || phase_ == Phase::grabbing) ? plane().index : 0;
}

std::string AcquisitionCore::where() const {
  return "sweep " + std::to_string(sweep_id_) + " plane " + std::to_string(plane().index);
}

std::optional<std::uint32_t> AcquisitionCore::frame_worker(std::uint32_t sweep_id, int plane_index) const {
  auto it = ledger_.find({sweep_id, plane_index});
  return it == ledger_.end() ? std::nullopt : it->second;
}

AcquisitionCore::Actions AcquisitionCore::start(Clock::time_point now) {
  Actions out;
  if (phase_ != Phase::idle) return out;
  phase_ = Phase::waiting_workers;
  try_begin_sweep(now, out);
  return out;
}

void AcquisitionCore::try_begin_sweep(Clock::time_point now, Actions& out) {
  // min_workers gates the first sweep (the deployment's workers come up); later ones go on with any live worker,
  // so losing one of several workers does not stop depth.
  if (lens_down_) {
    phase_ = Phase::paused_for_lens;
    return;
  }
  if (camera_down_) {
    phase_ = Phase::paused_for_camera;
    return;
  }
  const int needed = counters_.sweeps_started == 0 ? params_.min_workers : std::min(params_.min_workers, 1);
  if (workers_.size() < static_cast<std::size_t>(needed)) {
    phase_ = Phase::waiting_workers;
    return;
  }
  sweep_id_ = next_sweep_id_++;
  ++counters_.sweeps_started;
  sweep_started_ = now;
  plane_pos_ = 0;
  frames_this_sweep_ = 0;
  lens_s_ = camera_s_ = 0;
  // Keep the frames of the last keep_sweeps sweeps (this one included) for resending.
  retained_.push_back(sweep_id_);
  while (retained_.size() > static_cast<std::size_t>(params_.keep_sweeps)) {
    const std::uint32_t old = retained_.front();
    retained_.pop_front();
    for (auto it = ledger_.lower_bound({old, 0}); it != ledger_.end() && it->first.first == old;) {
      if (!it->second) {  // never reached a worker
        ++counters_.frames_lost;
        --counters_.frames_waiting;
      }
      it = ledger_.erase(it);
    }
    out.push_back(action(Kind::forget_sweep, old));
  }
  out.push_back(action(Kind::publish_sweep_info, sweep_id_));
  command_lens(now, out);
}

void AcquisitionCore::command_lens(Clock::time_point now, Actions& out) {
  AcquisitionAction a = action(Kind::send_lens_command, sweep_id_, plane().index);
  a.power_dpt = plane().power_dpt;
  out.push_back(a);
  ++counters_.lens_commands;
  if (lens_attempts_ == 0) lens_commanded_at_ = now;  // a retry keeps counting from the first command
  lens_deadline_ = now + ms(params_.lens_timeout_ms);
  phase_ = Phase::waiting_lens;
}

void AcquisitionCore::trigger(Actions& out) {
  out.push_back(action(Kind::trigger_and_grab, sweep_id_, plane().index));
  phase_ = Phase::grabbing;
}

AcquisitionCore::Actions AcquisitionCore::on_lens_state(const LensReply& r, Clock::time_point now) {
  Actions out;
  // Replies to an earlier command (a retried plane, an aborted sweep) or to someone else's are not ours to act on.
  if (phase_ != Phase::waiting_lens || r.sweep_id != sweep_id_ || r.plane_index != static_cast<std::uint32_t>(plane().index)) {
    ++counters_.stale_lens_states;
    return out;
  }
  if (!r.ok) {
    ++counters_.lens_errors;
    abort_sweep(now, where() + ": lens error: " + (r.message.empty() ? "unspecified" : r.message), out);
    return out;
  }
  if (!std::isfinite(r.applied_power_dpt) ||
      std::abs(r.applied_power_dpt - plane().power_dpt) > params_.power_tolerance_dpt) {
    ++counters_.lens_errors;
    std::ostringstream m;
    m << where() << ": lens applied " << r.applied_power_dpt << " dpt for a target of " << plane().power_dpt << " dpt";
    abort_sweep(now, m.str(), out);
    return out;
  }
  if (!r.settled) return out;  // a later LensState may say settled; the timeout bounds the wait
  lens_s_ += std::chrono::duration<double>(now - lens_commanded_at_).count();
  triggered_at_ = now;
  grab_attempts_ = 0;
  trigger(out);
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_grab(const GrabResult& g, Clock::time_point now) {
  Actions out;
  if (phase_ != Phase::grabbing) return out;
  if (!g.frame) {
    ++counters_.grab_timeouts;
    if (grab_attempts_ < params_.grab_retries) {
      ++grab_attempts_;
      out.push_back(error(where() + ": no frame after the trigger (late or lost); triggering again"));
      trigger(out);
    } else {
      abort_sweep(now, where() + ": no frame after " + std::to_string(grab_attempts_ + 1) + " triggers", out);
    }
    return out;
  }
  ++counters_.frames_grabbed;
  camera_s_ += std::chrono::duration<double>(now - triggered_at_).count();
  if (g.dropped_before > 0) {
    counters_.camera_dropped += g.dropped_before;
    out.push_back(error(where() + ": camera frame ids skipped " + std::to_string(g.dropped_before) +
                        " frame(s) before frame " + std::to_string(g.frame_id)));
  }
  ++frames_this_sweep_;
  deliver({sweep_id_, plane().index}, false, out);
  next_plane(now, out);
  return out;
}

void AcquisitionCore::deliver(FrameKey key, bool resend, Actions& out) {
  const std::optional<std::uint32_t> worker = workers_.choose();
  auto [it, added] = ledger_.try_emplace(key, std::nullopt);
  const bool was_waiting = !added && !it->second;
  it->second = worker;
  if (!worker) {
    if (!was_waiting) ++counters_.frames_waiting;
    out.push_back(error("sweep " + std::to_string(key.first) + " plane " + std::to_string(key.second) +
                        ": no live focus worker; the frame waits for one"));
    return;
  }
  if (was_waiting) --counters_.frames_waiting;
  workers_.note_sent(*worker);
  AcquisitionAction a = action(Kind::publish_frame, key.first, key.second);
  a.worker_id = *worker;
  a.resend = resend;
  out.push_back(a);
  ++(resend ? counters_.frames_resent : counters_.frames_published);
}

void AcquisitionCore::deliver_waiting(Actions& out) {
  for (auto& [key, worker] : ledger_) {
    if (!worker && workers_.size() > 0) deliver(key, true, out);
  }
}

void AcquisitionCore::next_plane(Clock::time_point now, Actions& out) {
  if (++plane_pos_ >= plan_.planes.size()) {
    plane_pos_ = plan_.planes.size() - 1;
    finish_sweep(now, false, "", out);
    return;
  }
  lens_attempts_ = 0;
  command_lens(now, out);
}

void AcquisitionCore::finish_sweep(Clock::time_point now, bool aborted, const std::string& reason, Actions& out) {
  AcquisitionAction a = action(Kind::sweep_finished, sweep_id_);
  a.report.sweep_id = sweep_id_;
  a.report.planes = static_cast<int>(plan_.planes.size());
  a.report.frames = frames_this_sweep_;
  a.report.aborted = aborted;
  a.report.reason = reason;
  a.report.duration_s = std::chrono::duration<double>(now - sweep_started_).count();
  a.report.lens_s = lens_s_;
  a.report.camera_s = camera_s_;
  out.push_back(a);
  ++(aborted ? counters_.sweeps_aborted : counters_.sweeps_completed);
  ++sweeps_done_;
  lens_attempts_ = grab_attempts_ = 0;
  if (stopping_ || (params_.sweeps > 0 && sweeps_done_ >= params_.sweeps)) {
    phase_ = Phase::finished;
    out.push_back(action(Kind::finished));
    return;
  }
  next_sweep_at_ = std::max(now, sweep_started_ + ms(params_.sweep_interval_ms));
  phase_ = Phase::between_sweeps;
  if (next_sweep_at_ <= now) try_begin_sweep(now, out);
}

void AcquisitionCore::abort_sweep(Clock::time_point now, const std::string& reason, Actions& out) {
  out.push_back(error(reason + "; sweep aborted"));
  finish_sweep(now, true, reason, out);
}

void AcquisitionCore::lose_worker(std::uint32_t worker_id, const std::string& why, Actions& out) {
  ++counters_.workers_lost;
  std::vector<FrameKey> held;
  for (const auto& [key, worker] : ledger_) {
    if (worker == worker_id) held.push_back(key);
  }
  out.push_back(error("focus worker " + std::to_string(worker_id) + " " + why + "; " + std::to_string(held.size()) +
                      " frame(s) of the last sweeps sent to it go to another worker"));
  for (const FrameKey& key : held) deliver(key, true, out);
}

AcquisitionCore::Actions AcquisitionCore::on_worker_status(const WorkerReport& r, Clock::time_point now) {
  Actions out;
  if (workers_.report(r, now)) {
    ++counters_.workers_joined;
    deliver_waiting(out);
  }
  if (phase_ == Phase::waiting_workers) try_begin_sweep(now, out);
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_worker_lost(std::uint32_t worker_id, Clock::time_point) {
  Actions out;
  if (workers_.remove(worker_id)) lose_worker(worker_id, "lost its liveliness", out);
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_worker_liveliness_lost(Clock::time_point now) {
  Actions out;
  // Some worker's writer died, but not which: the silent ones are the suspects.
  for (std::uint32_t id : workers_.expire(now, ms(2 * params_.worker_status_period_ms))) {
    lose_worker(id, "lost its liveliness (silent for over " + std::to_string(2 * params_.worker_status_period_ms) + " ms)",
                out);
  }
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_lens_health(bool lens_ok, const std::string& why,
                                                         Clock::time_point now) {
  Actions out;
  if (lens_ok == !lens_down_ || phase_ == Phase::finished) return out;
  lens_down_ = !lens_ok;
  if (lens_down_) {
    ++counters_.lens_pauses;
    out.push_back(error("lens_control lost the lens (" + why + "); sweeps paused"));
    if (phase_ == Phase::waiting_lens || phase_ == Phase::grabbing) abort_sweep(now, where() + ": lens lost", out);
    if (phase_ != Phase::finished) phase_ = Phase::paused_for_lens;
  } else if (phase_ == Phase::paused_for_lens) {
    try_begin_sweep(now, out);  // the lens is back: sweeps resume (waiting for workers first if need be)
  }
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_camera_health(bool camera_ok, const std::string& why,
                                                           Clock::time_point now) {
  Actions out;
  if (camera_ok == !camera_down_ || phase_ == Phase::finished) return out;
  camera_down_ = !camera_ok;
  if (camera_down_) {
    ++counters_.camera_pauses;
    out.push_back(error("camera lost (" + why + "); sweeps paused"));
    if (phase_ == Phase::waiting_lens || phase_ == Phase::grabbing) abort_sweep(now, where() + ": camera lost", out);
    // A lens pause already holds the sweeps; the camera is then awaited when the lens is back.
    if (phase_ != Phase::finished && phase_ != Phase::paused_for_lens) phase_ = Phase::paused_for_camera;
  } else if (phase_ == Phase::paused_for_camera) {
    try_begin_sweep(now, out);
  }
  return out;
}

AcquisitionCore::Actions AcquisitionCore::on_frame_refused(std::uint32_t sweep_id, int plane_index,
                                                           Clock::time_point now) {
  auto it = ledger_.find({sweep_id, plane_index});
  if (it == ledger_.end() || !it->second) return {};
  it->second.reset();
  ++counters_.frames_refused;
  ++counters_.frames_waiting;
  if (!resend_at_) resend_at_ = now + kResendDelay;
  return {};
}

AcquisitionCore::Actions AcquisitionCore::tick(Clock::time_point now) {
  Actions out;
  if (stopping_) return out;  // stopped: nothing more is sent (a finished run still resends a lost worker's frames)
  for (std::uint32_t id : workers_.expire(now, ms(params_.worker_timeout_ms))) {
    lose_worker(id, "silent for over " + std::to_string(params_.worker_timeout_ms) + " ms", out);
  }
  if (resend_at_ && now >= *resend_at_ && workers_.size() > 0) {
    resend_at_.reset();
    deliver_waiting(out);
  }
  switch (phase_) {
    case Phase::waiting_lens:
      if (now >= lens_deadline_) {
        ++counters_.lens_timeouts;
        if (lens_attempts_ < params_.lens_retries) {
          ++lens_attempts_;
          out.push_back(error(where() + ": no settled LensState within " + std::to_string(params_.lens_timeout_ms) +
                              " ms; commanding again"));
          command_lens(now, out);
        } else {
          abort_sweep(now,
                      where() + ": no settled LensState within " + std::to_string(params_.lens_timeout_ms) +
                          " ms after " + std::to_string(lens_attempts_ + 1) + " command(s)",
                      out);
        }
      }
      break;
    case Phase::between_sweeps:
      if (now >= next_sweep_at_) try_begin_sweep(now, out);
      break;
    case Phase::waiting_workers:
      try_begin_sweep(now, out);
      break;
    default:
      break;
  }
  return out;
}

AcquisitionCore::Actions AcquisitionCore::stop(Clock::time_point now) {
  Actions out;
  stopping_ = true;
  if (phase_ == Phase::waiting_lens || phase_ == Phase::grabbing) {
    finish_sweep(now, true, where() + ": stopped", out);
  }
  if (phase_ != Phase::finished) {
    phase_ = Phase::finished;
    out.push_back(action(Kind::finished));
  }
  return out;
}

bool AcquisitionCore::drained() const {
  if (phase_ != Phase::finished || counters_.frames_waiting > 0) return false;
  for (std::uint32_t id : workers_.ids()) {
    if (workers_.load(id).value_or(0) > 0) return false;
  }
  return true;
}

std::optional<AcquisitionCore::Clock::time_point> AcquisitionCore::next_deadline() const {
  std::optional<Clock::time_point> t;
  auto earliest = [&t](Clock::time_point c) {
    if (!t || c < *t) t = c;
  };
  if (phase_ == Phase::waiting_lens) earliest(lens_deadline_);
  if (phase_ == Phase::between_sweeps) earliest(next_sweep_at_);
  if (auto oldest = workers_.oldest_report()) earliest(*oldest + ms(params_.worker_timeout_ms));
  if (resend_at_ && workers_.size() > 0) earliest(*resend_at_);
  return t;
}

}  // namespace focusdepth
