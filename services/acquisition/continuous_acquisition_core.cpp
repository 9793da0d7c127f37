#include "acquisition/continuous_acquisition_core.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace focusdepth {
namespace {

using Kind = ContinuousAcquisitionAction::Kind;

ContinuousAcquisitionAction action(Kind kind, std::string message = {}) {
  ContinuousAcquisitionAction a;
  a.kind = kind;
  a.message = std::move(message);
  return a;
}

double focus_distance_m(const TwoLensOptics& optics, double power_dpt) {
  const double d = optics.plane_for_focal_power_m(power_dpt);
  return std::isfinite(d) && d > 0 ? d : 1.0e4;  // at or past infinity: as far as any scene reaches
}

}  // namespace

ContinuousAcquisitionCore::ContinuousAcquisitionCore(ContinuousSetup setup)
    : setup_(std::move(setup)),
      link_(setup_.params.lens_timeout_ms, setup_.params.lens_retries),
      next_sweep_id_(setup_.params.first_sweep_id) {}

bool ContinuousAcquisitionCore::finished() const {
  const int sweeps = setup_.params.sweeps;
  return failed_ || (sweeps > 0 && counters_.sweeps >= static_cast<std::uint64_t>(sweeps));
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::start(Clock::time_point now) {
  Actions out;
  if (phase_ != Phase::idle) return out;
  last_sweep_end_ = now;
  phase_ = Phase::waiting_workers;
  if (static_cast<int>(workers_.size()) < setup_.params.min_workers)
    out.push_back(action(Kind::log, "waiting for " + std::to_string(setup_.params.min_workers) + " focus worker(s)"));
  advance(now, out);
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_worker_report(const WorkerReport& r,
                                                                               Clock::time_point now) {
  Actions out;
  if (workers_.report(r, now)) out.push_back(action(Kind::log, "worker " + std::to_string(r.worker_id) + " joined"));
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_worker_liveliness_lost(Clock::time_point now) {
  Actions out;
  for (auto id : workers_.expire(now, 2 * std::chrono::milliseconds(setup_.params.worker_status_period_ms)))
    out.push_back(action(Kind::error, "worker " + std::to_string(id) + " lost (liveliness)"));
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_lens_state(const TriangleState& s,
                                                                            Clock::time_point now) {
  Actions out;
  perform_link(link_.on_lens_state(s, now), out);
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_lens_health(bool ok, const std::string& why,
                                                                             Clock::time_point now) {
  Actions out;
  // lens_control's ServiceHealth says why it lost the lens; the liveliness event names lens_control itself.
  const bool of_process = why.rfind("lens_control", 0) == 0;
  perform_link(link_.on_lens_health(ok, of_process ? why : "lens_control lost the lens: " + why, now), out);
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_camera_health(bool ok, const std::string& why,
                                                                               Clock::time_point now) {
  Actions out;
  perform_link(link_.on_camera_health(ok, why, now), out);
  return out;
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::tick(Clock::time_point now) {
  Actions out;
  perform_link(link_.tick(now), out);
  const int timeout_ms = setup_.params.worker_timeout_ms;
  for (auto id : workers_.expire(now, std::chrono::milliseconds(timeout_ms)))
    out.push_back(action(
        Kind::error, "worker " + std::to_string(id) + " silent for " + std::to_string(timeout_ms) + " ms, dropped"));
  advance(now, out);
  return out;
}

void ContinuousAcquisitionCore::advance(Clock::time_point now, Actions& out) {
  if (phase_ == Phase::waiting_workers && static_cast<int>(workers_.size()) >= setup_.params.min_workers) {
    phase_ = Phase::waiting_triangle;
    perform_link(link_.start(now), out);
  }
  // The triangle: asked for, and confirmed by lens_control's LensState with the waveform, before the camera runs
  // (or the link paused meanwhile: the frames are then counted unused until it resumes).
  if (phase_ == Phase::waiting_triangle && !failed_ &&
      (link_.wave() || link_.phase() != ContinuousLink::Phase::requesting)) {
    phase_ = Phase::running;
    out.push_back(action(Kind::start_camera));
  }
}

void ContinuousAcquisitionCore::perform_link(const ContinuousLink::Actions& link_actions, Actions& out) {
  using Link = ContinuousAction::Kind;
  for (const ContinuousAction& a : link_actions) {
    switch (a.kind) {
      case Link::request_triangle: {
        ContinuousAcquisitionAction r = action(Kind::request_triangle);
        r.request = a.request;  // echoed in the LensState: which request it answers
        out.push_back(std::move(r));
        break;
      }
      case Link::start_ramps: start_ramps(out); break;
      case Link::abort_ramp: {
        if (sweeper_ && sweeper_->collecting()) {
          const RampSweep& open = *sweeper_->collecting();
          ++counters_.ramps_aborted;
          std::ostringstream line;
          line << "ramp " << open.half << " (" << (open.rising ? "rising" : "falling") << "): " << open.frames.size()
               << " frames collected, ABORTED: " << a.message;
          out.push_back(action(Kind::report, line.str()));
        }
        drop_sweeper(out);
        break;
      }
      case Link::paused:
      case Link::resumed: out.push_back(action(Kind::log, "continuous: " + a.message)); break;
      case Link::error: out.push_back(action(Kind::error, a.message)); break;
      case Link::fail:
        failed_ = true;
        out.push_back(action(Kind::fail, a.message));
        break;
    }
  }
}

void ContinuousAcquisitionCore::start_ramps(Actions& out) {
  drop_sweeper(out);
  const AcquisitionParams& p = setup_.params;
  sweeper_.emplace(*link_.wave(), setup_.exposure_s, p.lag_s, p.min_ramp_frames, p.both_ramps);
  out.push_back(action(Kind::log, start_line()));
}

std::string ContinuousAcquisitionCore::start_line() const {
  const AcquisitionParams& p = setup_.params;
  const TriangleSweep& wave = *link_.wave();
  std::ostringstream line;
  line << "continuous sweep, triangle " << wave.low_dpt() << ".." << wave.high_dpt() << " dpt every "
       << wave.period_s() * 1000.0 << " ms (origin " << std::fixed << std::setprecision(3) << wave.origin_s()
       << " s), camera free-running at " << setup_.frame_rate_hz << " Hz, "
       << (p.both_ramps ? "both ramps" : "rising ramps") << ", lag " << p.lag_s * 1000.0 << " ms, frame stamp "
       << (p.camera_stamp ? "camera" : "system");
  return line.str();
}

void ContinuousAcquisitionCore::drop_sweeper(Actions& out) {
  if (sweeper_) ramp_totals_ += sweeper_->counters();
  sweeper_.reset();
  if (!kept_.empty()) {
    kept_.clear();
    ContinuousAcquisitionAction forget = action(Kind::forget_frames);
    forget.key = UINT64_MAX;
    out.push_back(std::move(forget));
  }
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_frame(const FrameStamps& stamps,
                                                                       Clock::time_point /*now*/) {
  Actions out;
  ++counters_.frames_grabbed;
  const double start_s = setup_.params.camera_stamp ? static_cast<double>(stamps.camera_ns) * 1e-9
                                                    : static_cast<double>(stamps.system_ns) * 1e-9 - setup_.exposure_s;
  if (!first_frame_s_) first_frame_s_ = start_s;
  last_frame_s_ = start_s;
  if (!link_.sweeping() || !sweeper_) {
    ++counters_.unused_paused;
    return out;
  }
  const std::uint64_t key = next_key_++;
  const std::uint64_t in_ramps_before = sweeper_->counters().frames_in_ramps;
  const std::optional<RampSweep> done = sweeper_->add(key, start_s);
  if (done) publish_ramp(*done, out);
  if (sweeper_->counters().frames_in_ramps > in_ramps_before) {
    kept_.insert(key);
    ContinuousAcquisitionAction keep = action(Kind::keep_frame);
    keep.key = key;
    out.push_back(std::move(keep));
  }
  forget_unneeded(out);
  return out;
}

void ContinuousAcquisitionCore::forget_unneeded(Actions& out) {
  const auto& open = sweeper_ ? sweeper_->collecting() : std::optional<RampSweep>{};
  const std::uint64_t keep_from = open && !open->frames.empty() ? open->frames.front().key : UINT64_MAX;
  if (kept_.empty() || *kept_.begin() >= keep_from) return;
  kept_.erase(kept_.begin(), kept_.lower_bound(keep_from));
  ContinuousAcquisitionAction forget = action(Kind::forget_frames);
  forget.key = keep_from;
  out.push_back(std::move(forget));
}

void ContinuousAcquisitionCore::publish_ramp(RampSweep ramp, Actions& out) {
  // Planes near to far whichever way the lens went, as a stepped plan lists them (plane 1 the nearest): a rising
  // ramp's frames go out in reverse. (The depth computation does not need it: one order for every sweep is
  // simply easier to read in records and logs.)
  if (ramp.rising) std::reverse(ramp.frames.begin(), ramp.frames.end());
  ContinuousAcquisitionAction a = action(Kind::publish_sweep);
  ContinuousSweep& sweep = a.sweep;
  sweep.sweep_id = next_sweep_id_++;
  for (const RampFrame& f : ramp.frames) {
    sweep.distance_m.push_back(focus_distance_m(setup_.optics, f.power_dpt));
    sweep.power_dpt.push_back(f.power_dpt);
  }
  for (std::size_t i = 0; i < ramp.frames.size(); ++i) {
    if (kept_.count(ramp.frames[i].key) == 0) continue;  // its pixels could not be kept
    const auto worker = workers_.choose();
    if (!worker) {
      ++counters_.no_worker;
      continue;
    }
    // Counted as sent before DDS takes it: the next frame's choice sees this one's load.
    workers_.note_sent(*worker);
    sweep.frames.push_back({ramp.frames[i].key, static_cast<std::uint32_t>(i + 1), *worker});
  }
  in_flight_ = InFlight{sweep.sweep_id, std::move(ramp), static_cast<std::uint32_t>(sweep.frames.size())};
  out.push_back(std::move(a));
}

ContinuousAcquisitionCore::Actions ContinuousAcquisitionCore::on_sweep_published(
    std::uint32_t sweep_id, const std::vector<std::uint32_t>& refused_planes, Clock::time_point now) {
  Actions out;
  if (!in_flight_ || in_flight_->sweep_id != sweep_id) return out;
  const InFlight f = std::move(*in_flight_);
  in_flight_.reset();
  const std::uint32_t refused = static_cast<std::uint32_t>(std::min<std::size_t>(refused_planes.size(), f.addressed));
  const std::uint32_t sent = f.addressed - refused;
  counters_.frames_published += sent;
  std::ostringstream line;
  line << "sweep " << sweep_id << ": " << sent << "/" << f.ramp.frames.size() << " frames ("
       << (f.ramp.rising ? "rising" : "falling") << " ramp " << f.ramp.half << ", " << std::fixed
       << std::setprecision(3) << f.ramp.frames.front().power_dpt << ".." << f.ramp.frames.back().power_dpt
       << " dpt) in " << std::chrono::duration<double>(now - last_sweep_end_).count() << " s";
  out.push_back(action(Kind::report, line.str()));
  last_sweep_end_ = now;
  ++counters_.sweeps;
  if (finished()) out.push_back(action(Kind::done));
  return out;
}

void ContinuousAcquisitionCore::finish() {
  Actions ignored;  // the node drops what it kept at the end anyway
  drop_sweeper(ignored);
}

std::string ContinuousAcquisitionCore::summary(std::uint64_t camera_losses, std::uint64_t camera_reopens) const {
  RampCounters rc = ramp_totals_;
  if (sweeper_) rc += sweeper_->counters();
  const ContinuousCounters& lc = link_.counters();
  const ContinuousAcquisitionCounters& c = counters_;
  const double span_s =
      first_frame_s_ && last_frame_s_ && *last_frame_s_ > *first_frame_s_ ? *last_frame_s_ - *first_frame_s_ : 0;
  std::ostringstream line;
  line << "continuous: " << c.sweeps << " sweeps, " << c.ramps_aborted << " ramps aborted, " << c.frames_published
       << " frames published, " << c.no_worker << " with no worker; camera " << c.frames_grabbed << " frames, "
       << c.grab_timeouts << " timeouts";
  line << std::fixed << std::setprecision(1) << ", " << (span_s > 0 ? (c.frames_grabbed - 1) / span_s : 0.0) << " fps";
  line << "; before the first whole ramp " << rc.frames_before_first_ramp << ", in ramps " << rc.frames_in_ramps
       << ", falling " << rc.frames_falling << ", across a turn " << rc.frames_straddling << ", short ramps "
       << rc.short_ramps << " (" << rc.frames_in_short_ramps << " frames), late " << rc.frames_late << ", while paused "
       << c.unused_paused << "; lens pauses " << lc.lens_pauses << ", camera pauses " << lc.camera_pauses << " (losses "
       << camera_losses << ", reopens " << camera_reopens << "), triangle requests " << lc.triangle_requests
       << ", triangle ended " << lc.triangle_ended;
  return line.str();
}

}  // namespace focusdepth
