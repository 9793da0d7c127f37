// AcquisitionNode's continuous mode (acquisition.mode: continuous): the lens runs its triangle over the plan's
// focal-power range, the camera runs free, and RampSweeper turns each rising ramp (or each ramp) into one sweep — SweepInfo with
// the frames' own focus distances, then the frames to the least loaded workers. ContinuousLink keeps it running: a
// lens lost under lens_control or a vanished camera aborts the ramp being collected (printed ABORTED, never a
// sweep) and pauses; the lens back, the triangle is asked for again (a new origin); the camera is reopened with the
// doubling delay and free-runs again. Not in this mode (yet): resending a lost worker's frames.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "acquisition_node.hpp"
#include "camera/focal_frame_codec.hpp"
#include "dds/stamp.hpp"
#include "optics/two_lens_optics.hpp"
#include "ramp_sweeper.hpp"

namespace focusdepth {

namespace {

double focus_distance_m(const TwoLensOptics& optics, double power_dpt) {
  const double d = optics.plane_for_focal_power_m(power_dpt);
  return std::isfinite(d) && d > 0 ? d : 1.0e4;  // at or past infinity: as far as any scene reaches
}

}  // namespace

void AcquisitionNode::wait_for_lens_control(const std::atomic<bool>& stop) {
  // Volatile topics lose what is written before the peer is discovered: the first LensCommands would vanish.
  const auto discovery_until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  const auto step = std::chrono::milliseconds(100);
  while (!stop && !(lens_writer_->wait_for_matched(1, step) && lens_reader_->wait_for_matched(1, step))) {
    if (std::chrono::steady_clock::now() >= discovery_until) {
      error("no lens_control discovered within 10 s (LensCommand/LensState); sweeping anyway");
      break;
    }
  }
}

int AcquisitionNode::run_continuous(const std::atomic<bool>& stop) {
  const AcquisitionParams& p = config_.params;
  wait_for_lens_control(stop);
  double low = config_.plan.planes.front().power_dpt, high = low;
  for (const FocalPlane& plane : config_.plan.planes) {
    low = std::min(low, plane.power_dpt);
    high = std::max(high, plane.power_dpt);
  }
  WorkerPool pool;
  ContinuousLink link(p.lens_timeout_ms, p.lens_retries);
  const double exposure_s = config_.camera.exposure_us * 1e-6;
  const TwoLensOptics optics(config_.optics);
  std::optional<RampSweeper> sweeper;  // on the confirmed waveform, while sweeping
  RampCounters ramp_totals;            // of the sweepers before this one
  std::map<std::uint64_t, msg::FocalFrame> pending;  // frames of the ramp being collected, by grab number
  std::uint32_t next_sweep_id = p.first_sweep_id;
  int sweeps_done = 0, status = 0;
  bool failed = false;
  std::uint64_t grabbed = 0, published = 0, no_worker = 0, timeouts = 0, unused_paused = 0, ramps_aborted = 0;
  std::optional<double> first_frame_s, last_frame_s;
  Clock::time_point last_sweep_end = Clock::now();

  const auto drop_sweeper = [&] {
    if (sweeper) ramp_totals += sweeper->counters();
    sweeper.reset();
    pending.clear();
  };
  const auto perform_link = [&](const ContinuousLink::Actions& actions) {
    using Kind = ContinuousAction::Kind;
    for (const ContinuousAction& a : actions) {
      switch (a.kind) {
        case Kind::request_triangle: {
          msg::LensCommand c;
          c.stamp_ns(stamp_now_ns());
          c.sweep_id(a.request);  // echoed in the LensState: which request it answers
          c.drive(msg::LENS_DRIVE_TRIANGLE);
          c.low_dpt(low);
          c.high_dpt(high);
          c.period_s(p.period_s);
          c.target_power_dpt(std::numeric_limits<double>::quiet_NaN());
          if (lens_writer_->publish(c)) health_.count_published();
          break;
        }
        case Kind::start_ramps: {
          drop_sweeper();
          const TriangleSweep& wave = *link.wave();
          sweeper.emplace(wave, exposure_s, p.lag_s, p.min_ramp_frames, p.both_ramps);
          std::ostringstream line;
          line << "acquisition: continuous sweep, triangle " << wave.low_dpt() << ".." << wave.high_dpt() << " dpt every "
               << wave.period_s() * 1000.0 << " ms (origin " << std::fixed << std::setprecision(3) << wave.origin_s()
               << " s), camera free-running at " << config_.camera.frame_rate_hz.value_or(0) << " Hz, "
               << (p.both_ramps ? "both ramps" : "rising ramps") << ", lag " << p.lag_s * 1000.0 << " ms, frame stamp "
               << (p.camera_stamp ? "camera" : "system");
          std::cerr << line.str() << std::endl;
          break;
        }
        case Kind::abort_ramp: {
          if (sweeper && sweeper->collecting()) {
            const RampSweep& open = *sweeper->collecting();
            ++ramps_aborted;
            std::cout << "ramp " << open.half << " (" << (open.rising ? "rising" : "falling") << "): "
                      << open.frames.size() << " frames collected, ABORTED: " << a.message << std::endl;
          }
          drop_sweeper();
          break;
        }
        case Kind::paused:
        case Kind::resumed: std::cerr << "acquisition: continuous: " << a.message << std::endl; break;
        case Kind::error: error(a.message); break;
        case Kind::fail:
          error(a.message);
          failed = true;
          break;
      }
    }
  };
  // Takes in what the DDS callbacks queued, waiting until `until` for the first event.
  const auto take_events = [&](Clock::time_point until) {
    std::deque<Event> events;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, until, [this] { return !events_.empty(); });
      events.swap(events_);
    }
    const auto now = Clock::now();
    for (const Event& e : events) {
      if (const auto* w = std::get_if<WorkerReport>(&e)) {
        if (pool.report(*w, now)) std::cerr << "acquisition: worker " << w->worker_id << " joined" << std::endl;
      } else if (std::holds_alternative<LivelinessLost>(e)) {
        for (auto id : pool.expire(now, 2 * std::chrono::milliseconds(p.worker_status_period_ms)))
          error("worker " + std::to_string(id) + " lost (liveliness)");
      } else if (const auto* l = std::get_if<TriangleState>(&e)) {
        perform_link(link.on_lens_state(*l, now));
      } else if (const auto* h = std::get_if<LensHealth>(&e)) {
        // lens_control's ServiceHealth says why it lost the lens; the liveliness event names lens_control itself.
        const bool of_process = h->why.rfind("lens_control", 0) == 0;
        perform_link(link.on_lens_health(h->ok, of_process ? h->why : "lens_control lost the lens: " + h->why, now));
      }
    }
    perform_link(link.tick(now));
    for (auto id : pool.expire(now, std::chrono::milliseconds(p.worker_timeout_ms)))
      error("worker " + std::to_string(id) + " silent for " + std::to_string(p.worker_timeout_ms) + " ms, dropped");
  };

  health_.set_state(msg::HEALTH_OK);
  health_.publish_now();
  bool said_waiting = false;
  while (!stop && static_cast<int>(pool.size()) < p.min_workers) {
    if (!said_waiting) std::cerr << "acquisition: waiting for " << p.min_workers << " focus worker(s)" << std::endl;
    said_waiting = true;
    take_events(Clock::now() + std::chrono::milliseconds(50));
  }

  // The triangle: asked for, and confirmed by lens_control's LensState with the waveform, before the camera runs.
  perform_link(link.start(Clock::now()));
  while (!stop && !failed && !link.wave() && link.phase() == ContinuousLink::Phase::requesting)
    take_events(link.next_deadline().value_or(Clock::now() + std::chrono::milliseconds(50)));
  if (stop) return 0;
  if (failed) return 1;

  const auto publish_ramp = [&](RampSweep ramp) {
    // Planes near to far whichever way the lens went, as a stepped plan lists them (plane 1 the nearest): a rising
    // ramp's frames go out in reverse. (The depth computation does not need it: one order for every sweep is
    // simply easier to read in records and logs.)
    if (ramp.rising) std::reverse(ramp.frames.begin(), ramp.frames.end());
    const std::uint32_t sweep_id = next_sweep_id++;
    msg::SweepInfo info;
    info.stamp_ns(stamp_now_ns());
    info.sweep_id(sweep_id);
    info.plane_count(static_cast<std::uint32_t>(ramp.frames.size()));
    info.plan_kind(msg::PLAN_EXPLICIT);
    info.subsampled(false);
    for (const RampFrame& f : ramp.frames) {
      info.distance_m().push_back(focus_distance_m(optics, f.power_dpt));
      info.power_dpt().push_back(f.power_dpt);
    }
    info.width(static_cast<std::uint32_t>(config_.camera.width));
    info.height(static_cast<std::uint32_t>(config_.camera.height));
    if (sweep_writer_->publish(info)) health_.count_published();
    int sent = 0;
    for (std::size_t i = 0; i < ramp.frames.size(); ++i) {
      auto it = pending.find(ramp.frames[i].key);
      if (it == pending.end()) continue;
      msg::FocalFrame& f = it->second;
      f.sweep_id(sweep_id);
      f.plane_index(static_cast<std::uint32_t>(i + 1));
      f.power_dpt(ramp.frames[i].power_dpt);
      f.focus_distance_m(info.distance_m()[i]);
      const auto worker = pool.choose();
      if (!worker) {
        ++no_worker;
        continue;
      }
      f.worker_id(*worker);
      if (frame_writer_->publish(f)) {
        pool.note_sent(*worker);
        health_.count_published();
        ++published;
        ++sent;
      } else {
        error("sweep " + std::to_string(sweep_id) + " plane " + std::to_string(i + 1) + ": FocalFrame refused");
      }
    }
    const auto now = Clock::now();
    std::ostringstream line;
    line << "sweep " << sweep_id << ": " << sent << "/" << ramp.frames.size() << " frames ("
         << (ramp.rising ? "rising" : "falling") << " ramp " << ramp.half << ", " << std::fixed << std::setprecision(3) << ramp.frames.front().power_dpt << ".."
         << ramp.frames.back().power_dpt << " dpt) in " << std::chrono::duration<double>(now - last_sweep_end).count()
         << " s";
    std::cout << line.str() << std::endl;
    last_sweep_end = now;
    ++sweeps_done;
  };
  const auto prune = [&] {
    const auto& open = sweeper ? sweeper->collecting() : std::optional<RampSweep>{};
    const std::uint64_t keep_from = open && !open->frames.empty() ? open->frames.front().key : UINT64_MAX;
    pending.erase(pending.begin(), pending.lower_bound(keep_from));
  };

  camera_->start();
  publish_camera_counters();
  Clock::time_point counters_due = Clock::now();
  std::uint64_t key = 0;
  while (!stop && !failed && (p.sweeps == 0 || sweeps_done < p.sweeps)) {
    take_events(Clock::now());
    // Aravis' heartbeat may have found the camera gone between grabs; a lost one is reopened, then free-runs again.
    if (camera_ && camera_->lost()) {
      const std::string why = "camera " + config_.camera.device + ": " + camera_->lost_reason();
      camera_lost();
      perform_link(link.on_camera_health(false, why, Clock::now()));
    }
    if (!camera_) {
      if (try_reopen_camera()) perform_link(link.on_camera_health(true, "", Clock::now()));
      publish_camera_counters();
      Clock::time_point wake_at = Clock::now() + std::chrono::milliseconds(50);
      if (!reopening_.valid()) wake_at = std::min(wake_at, next_reopen_at_);
      if (reopening_.valid()) wake_at = std::min(wake_at, Clock::now() + std::chrono::milliseconds(10));
      take_events(wake_at);
      continue;
    }
    std::optional<GrabbedFrame> frame;
    try {
      frame = camera_->grab();  // free-running: drained while paused too, so no stale frame is taken on resume
    } catch (const Error& e) {  // a camera fault or a bad buffer: counted, the run goes on
      if (!camera_->lost()) error(std::string("grab: ") + e.what());  // a lost camera is reported by camera_lost
      continue;
    }
    if (!frame) {
      ++timeouts;
      continue;
    }
    ++grabbed;
    const double start_s = p.camera_stamp ? static_cast<double>(frame->camera_timestamp_ns) * 1e-9
                                          : static_cast<double>(frame->system_timestamp_ns) * 1e-9 - exposure_s;
    if (!first_frame_s) first_frame_s = start_s;
    last_frame_s = start_s;
    // Events that came during the grab (the lens lost meanwhile) count before this frame is placed.
    take_events(Clock::now());
    if (!link.sweeping() || !sweeper) {
      ++unused_paused;
      continue;
    }
    const std::uint64_t k = key++;
    const RampCounters before = sweeper->counters();
    const std::optional<RampSweep> done = sweeper->add(k, start_s);
    if (done) publish_ramp(*done);
    if (sweeper->counters().frames_in_ramps > before.frames_in_ramps) {
      msg::FocalFrame f;
      f.stamp_ns(stamp_now_ns());
      f.frame_id(frame->frame_id);
      f.exposure_us(config_.camera.exposure_us);
      try {
        set_focal_frame_pixels(f, frame->image());
        pending.emplace(k, std::move(f));
      } catch (const InputError& e) {
        error("frame " + std::to_string(frame->frame_id) + ": " + e.what());
      }
    }
    prune();
    // Per frame the counters change, but ServiceHealth goes out once a health period: refresh them every 100 ms
    // rather than on every frame (up to the camera's 751 a second), and once more at the end.
    if (const auto now = Clock::now(); now >= counters_due) {
      publish_camera_counters();
      counters_due = now + std::chrono::milliseconds(100);
    }
  }
  if (failed) status = 1;
  if (!stop && !failed && (p.sweeps == 0 || sweeps_done < p.sweeps) && sweeper) {
    if (auto last = sweeper->flush()) publish_ramp(*last);
  }
  drop_sweeper();
  frame_writer_->wait_for_acknowledgments(std::chrono::seconds(2));
  if (camera_) camera_->stop();
  publish_camera_counters();
  const RampCounters& rc = ramp_totals;
  const ContinuousCounters& lc = link.counters();
  const double span_s = first_frame_s && last_frame_s && *last_frame_s > *first_frame_s ? *last_frame_s - *first_frame_s : 0;
  std::ostringstream line;
  line << "acquisition: continuous: " << sweeps_done << " sweeps, " << ramps_aborted << " ramps aborted, " << published
       << " frames published, " << no_worker << " with no worker; camera " << grabbed << " frames, " << timeouts
       << " timeouts";
  line << std::fixed << std::setprecision(1) << ", " << (span_s > 0 ? (grabbed - 1) / span_s : 0.0) << " fps";
  line << "; before the first whole ramp " << rc.frames_before_first_ramp << ", in ramps " << rc.frames_in_ramps << ", falling " << rc.frames_falling << ", across a turn "
       << rc.frames_straddling << ", short ramps " << rc.short_ramps << " (" << rc.frames_in_short_ramps
       << " frames), late " << rc.frames_late << ", while paused " << unused_paused << "; lens pauses "
       << lc.lens_pauses << ", camera pauses " << lc.camera_pauses << " (losses " << camera_losses_ << ", reopens "
       << camera_reopens_ << "), triangle requests " << lc.triangle_requests << ", triangle ended " << lc.triangle_ended;
  std::cerr << line.str() << std::endl;
  health_.set_state(msg::HEALTH_STOPPING);
  return status != 0 || ramps_aborted > 0 ? 1 : status;
}

}  // namespace focusdepth
