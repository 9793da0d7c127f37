#include "acquisition/acquisition_node.hpp"

#include <iomanip>
#include <optional>
#include <iostream>
#include <sstream>

#include "acquisition/acquisition_inputs.hpp"
#include "camera/focal_frame_codec.hpp"
#include "dds/stamp.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

msg::SweepPlanKind plan_kind(const std::string& name) {
  if (name == "uniform_distance") return msg::PLAN_UNIFORM_DISTANCE;
  if (name == "uniform_diopters") return msg::PLAN_UNIFORM_DIOPTERS;
  if (name == "depth_of_field") return msg::PLAN_DEPTH_OF_FIELD;
  return msg::PLAN_EXPLICIT;
}

}  // namespace

AcquisitionNode::AcquisitionNode(const AcquisitionConfig& config)
    : config_(config),
      core_(config.params, config.plan),
      camera_(std::make_unique<AravisCamera>(config.camera)),
      participant_(config.dds, "acquisition"),
      health_(participant_, "acquisition", config.params.instance,
              std::chrono::milliseconds(static_cast<int>(config.params.health_period_s * 1000))) {
  sweep_writer_ = participant_.make_writer<msg::SweepInfo>();
  lens_writer_ = participant_.make_writer<msg::LensCommand>();
  frame_writer_ = participant_.make_writer<msg::FocalFrame>();
  if (config.dds.zero_copy) local_frames_ = std::make_unique<LocalFrameSender>(participant_);
  const bool continuous = config.params.mode == AcquisitionMode::continuous;
  ReaderOptions lens_options;
  // Continuous mode: lens_control gone (its LensState writer's lease ran out) is a lens lost — the triangle it ran
  // is not to be trusted — and a lens_control alive again (restarted: focal-power mode) means asking again.
  if (continuous) {
    lens_options.on_liveliness_changed = [this](int alive) {
      const int before = lens_writers_alive_.exchange(alive);
      if (alive == 0 && before > 0) push(LensHealth{false, "lens_control gone (LensState liveliness lost)"});
      if (alive > 0 && before == 0) push(LensHealth{true, ""});
    };
  }
  const std::uint64_t created_ns = stamp_now_ns();
  lens_reader_ = participant_.make_reader<msg::LensState>(
      [this, continuous, created_ns](const msg::LensState& s) {
        health_.count_received();
        if (continuous) {
          // LensState is transient local: an earlier run's answers (its request numbers, its waveforms) arrive
          // on discovery and must not pass for this run's.
          if (s.stamp_ns() < created_ns) return;
          push(triangle_state_from_sample(s));
        } else {
          push(lens_reply_from_sample(s));
        }
      },
      std::move(lens_options));
  worker_reader_ = participant_.make_reader<msg::WorkerStatus>(
      [this](const msg::WorkerStatus& w) {
        health_.count_received();
        push(WorkerReport{w.worker_id(), w.backlog(), w.processed(), w.errors()});
      },
      ReaderOptions{.on_liveliness_changed = [this](int alive) {
        if (alive < alive_workers_.exchange(alive)) push(LivelinessLost{});
      }});
  health_reader_ = participant_.make_reader<msg::ServiceHealth>([this](const msg::ServiceHealth& h) {
    if (std::string(h.service().c_str()) != "lens_control") return;
    push(LensHealth{h.state() != msg::HEALTH_FAILED, h.last_error().c_str()});
  });
}

AcquisitionNode::~AcquisitionNode() {
  health_reader_.reset();
  worker_reader_.reset();  // no callback after this
  lens_reader_.reset();
}

void AcquisitionNode::push(Event e) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back(std::move(e));
  }
  wake_.notify_one();
}

int AcquisitionNode::run(const std::atomic<bool>& stop) {
  if (config_.params.mode == AcquisitionMode::continuous) return run_continuous(stop);
  wait_for_lens_control(stop);
  camera_->start();
  publish_camera_counters();
  health_.set_state(msg::HEALTH_OK);
  health_.publish_now();
  using Clock = AcquisitionCore::Clock;
  perform(core_.start(Clock::now()));
  bool said_waiting = false;
  // After the last sweep, frames may still sit with a worker that could die: drain them (bounded).
  const auto drain_limit = std::chrono::milliseconds(config_.params.worker_timeout_ms + 1000);
  std::optional<Clock::time_point> drain_until;
  while (!stop) {
    if (core_.finished()) {
      if (!drain_until) drain_until = Clock::now() + drain_limit;
      if (core_.drained()) break;
      if (Clock::now() >= *drain_until) {
        error("workers still had frames " + std::to_string(drain_limit.count()) + " ms after the last sweep");
        break;
      }
    }
    // Aravis' heartbeat may have found the camera gone between grabs.
    if (camera_ && camera_->lost()) camera_lost();
    if (!camera_) try_reopen_camera();
    publish_camera_counters();
    // Wake for an event, a deadline of the core, a camera reopen, or every 50 ms to look at `stop`.
    Clock::time_point wake_at = Clock::now() + std::chrono::milliseconds(50);
    if (auto d = core_.next_deadline()) wake_at = std::min(wake_at, *d);
    if (!camera_ && !reopening_.valid()) wake_at = std::min(wake_at, next_reopen_at_);
    if (reopening_.valid()) wake_at = std::min(wake_at, Clock::now() + std::chrono::milliseconds(10));
    // A camera call can block for seconds (a vanished camera's trigger): what arrived meanwhile (a worker's status,
    // above all) is taken in before tick judges anyone silent.
    for (auto events = take_events(wake_at); !events.empty() && !stop; events = take_events(Clock::now())) {
      for (const Event& e : events) handle(e);
    }
    perform(core_.tick(Clock::now()));
    if (core_.phase() == AcquisitionCore::Phase::waiting_workers && !said_waiting) {
      log_info("acquisition: waiting for ", config_.params.min_workers, " focus worker(s)");
      said_waiting = true;
    }
  }
  if (!core_.finished()) {
    const bool aborted_before = aborted_any_;
    perform(core_.stop(Clock::now()));  // reports the interrupted sweep as aborted: stopped
    aborted_any_ = aborted_before;      // being stopped is not a failure
  }
  // Reliable frames still in flight to the workers: let them be acknowledged before the writers go away.
  frame_writer_->wait_for_acknowledgments(std::chrono::seconds(2));
  if (local_frames_) local_frames_->wait_for_acknowledgments(std::chrono::seconds(2));
  if (camera_) camera_->stop();
  publish_camera_counters();
  const AcquisitionCounters& c = core_.counters();
  const StreamCounters s = camera_counters();
  log_info("acquisition: ", c.sweeps_completed, " sweeps complete, ", c.sweeps_aborted, " aborted; ",
           c.frames_published, " frames published, ", c.frames_resent, " resent, ", c.frames_lost + c.frames_waiting,
           " lost; lens timeouts ", c.lens_timeouts, ", errors ", c.lens_errors, "; camera timeouts ", s.timeouts,
           ", dropped ", s.dropped, ", incomplete ", s.incomplete, ", malformed ", s.malformed, "; workers lost ",
           c.workers_lost, "; camera losses ", camera_losses_, ", reopens ", camera_reopens_, "; stream completed ",
           s.completed, ", failures ", s.failures, ", underruns ", s.underruns, ", resent packets ", s.resent_packets,
           ", missing packets ", s.missing_packets);
  log_zero_copy();
  health_.set_state(msg::HEALTH_STOPPING);
  return aborted_any_ ? 1 : 0;
}

void AcquisitionNode::handle(const Event& e) {
  const auto now = Clock::now();
  if (const auto* r = std::get_if<LensReply>(&e)) perform(core_.on_lens_state(*r, now));
  if (const auto* w = std::get_if<WorkerReport>(&e)) {
    if (local_frames_) local_frames_->prepare(w->worker_id);  // probes it, as its reports come
    perform(core_.on_worker_status(*w, now));
  }
  if (std::holds_alternative<LivelinessLost>(e)) perform(core_.on_worker_liveliness_lost(now));
  if (const auto* h = std::get_if<LensHealth>(&e)) {
    const bool was_paused = core_.phase() == AcquisitionCore::Phase::paused_for_lens;
    perform(core_.on_lens_health(h->ok, h->why, now));
    const bool paused = core_.phase() == AcquisitionCore::Phase::paused_for_lens;
    if (paused != was_paused)
      log_at(paused ? LogLevel::warn : LogLevel::info,
             "acquisition: ", paused ? "lens lost, sweeps paused" : "lens back, sweeps resume");
  }
}

void AcquisitionNode::perform(const AcquisitionCore::Actions& actions) {
  using Kind = AcquisitionAction::Kind;
  for (const AcquisitionAction& a : actions) {
    switch (a.kind) {
      case Kind::publish_sweep_info: publish_sweep_info(a.sweep_id); break;
      case Kind::send_lens_command: send_lens_command(a); break;
      case Kind::trigger_and_grab: {
        const GrabResult g = trigger_and_grab(a);
        if (!camera_ || camera_->lost()) {
          camera_lost();  // instead of the grab's result: the core aborts the sweep rather than retrying it
        } else {
          perform(core_.on_grab(g, AcquisitionCore::Clock::now()));
        }
        break;
      }
      case Kind::publish_frame: publish_frame(a); break;
      case Kind::forget_sweep:
        for (auto it = frames_.lower_bound({a.sweep_id, 0}); it != frames_.end() && it->first.first == a.sweep_id;) {
          it = frames_.erase(it);
        }
        break;
      case Kind::sweep_finished: report_sweep(a.report); break;
      case Kind::error: error(a.message); break;
      case Kind::finished: break;
    }
  }
}

void AcquisitionNode::publish_sweep_info(std::uint32_t sweep_id) {
  msg::SweepInfo info;
  info.stamp_ns(stamp_now_ns());
  info.sweep_id(sweep_id);
  info.plane_count(static_cast<std::uint32_t>(config_.plan.planes.size()));
  info.plan_kind(plan_kind(config_.plan_kind));
  info.subsampled(config_.subsampled);
  for (const FocalPlane& p : config_.plan.planes) {
    info.distance_m().push_back(p.distance_m);
    info.power_dpt().push_back(p.power_dpt);
  }
  info.width(static_cast<std::uint32_t>(config_.camera.width));
  info.height(static_cast<std::uint32_t>(config_.camera.height));
  if (sweep_writer_->publish(info)) {
    health_.count_published();
  } else {
    error("sweep " + std::to_string(sweep_id) + ": SweepInfo refused by DDS");
  }
}

void AcquisitionNode::send_lens_command(const AcquisitionAction& a) {
  msg::LensCommand c;
  c.stamp_ns(stamp_now_ns());
  c.sweep_id(a.sweep_id);
  c.plane_index(static_cast<std::uint32_t>(a.plane_index));
  c.target_power_dpt(a.power_dpt);
  if (lens_writer_->publish(c)) {
    health_.count_published();
  } else {
    error("sweep " + std::to_string(a.sweep_id) + " plane " + std::to_string(a.plane_index) +
          ": LensCommand refused by DDS");
  }
}

GrabResult AcquisitionNode::trigger_and_grab(const AcquisitionAction& a) {
  GrabResult result;
  const std::string where = "sweep " + std::to_string(a.sweep_id) + " plane " + std::to_string(a.plane_index);
  if (!camera_) return result;
  try {
    camera_->flush();  // a stale frame must not pass for this plane's
    // A hardware trigger: the external line fires; the first frame after the flush is the settled lens's.
    if (config_.camera.trigger == TriggerMode::software) camera_->software_trigger();
    const auto frame = camera_->grab();
    if (!frame) return result;
    const FocalPlane& plane = config_.plan.planes[static_cast<std::size_t>(a.plane_index - 1)];
    msg::FocalFrame f;
    f.stamp_ns(stamp_now_ns());
    f.sweep_id(a.sweep_id);
    f.plane_index(static_cast<std::uint32_t>(a.plane_index));
    f.frame_id(frame->frame_id);
    f.focus_distance_m(plane.distance_m);
    f.power_dpt(plane.power_dpt);
    f.exposure_us(config_.camera.exposure_us);
    // Decoding validates the camera's bytes; MONO10/12 travel as their 16-bit container, Bayer as luminance.
    set_focal_frame_pixels(f, frame->image());
    frames_[{a.sweep_id, a.plane_index}] = std::move(f);
    result.frame = true;
    result.frame_id = frame->frame_id;
    result.dropped_before = frame->dropped_before;
  } catch (const Error& e) {  // the camera's fault (CameraError) or its bytes' (InputError)
    if (!camera_->lost()) error(where + ": " + e.what());  // a lost camera is reported once, by camera_lost
  }
  return result;
}

void AcquisitionNode::publish_frame(const AcquisitionAction& a) {
  auto it = frames_.find({a.sweep_id, a.plane_index});
  if (it == frames_.end()) {
    error("sweep " + std::to_string(a.sweep_id) + " plane " + std::to_string(a.plane_index) + ": frame not kept");
    return;
  }
  it->second.worker_id(a.worker_id);
  if (send_frame(it->second)) {
    health_.count_published();
  } else {
    error("sweep " + std::to_string(a.sweep_id) + " plane " + std::to_string(a.plane_index) +
          ": FocalFrame refused by DDS; sent again");
    perform(core_.on_frame_refused(a.sweep_id, a.plane_index, Clock::now()));
  }
}

void AcquisitionNode::log_zero_copy() const {
  if (!local_frames_) return;
  log_info("acquisition: ", local_frames_->frames_sent(), " frames zero-copy (data sharing), ",
           local_frames_->failures(), " loans or writes refused, ", local_frames_->overflows(),
           " sent on the sequence topic as the worker's local history was full");
}

bool AcquisitionNode::send_frame(const msg::FocalFrame& f) {
  if (local_frames_ && local_frames_->publish(f)) return true;
  return frame_writer_->publish(f);
}

void AcquisitionNode::report_sweep(const SweepReport& r) {
  std::ostringstream line;
  line << "sweep " << r.sweep_id << ": " << r.frames << "/" << r.planes << " frames in " << std::fixed
       << std::setprecision(3) << r.duration_s << " s (lens " << r.lens_s << " s, camera " << r.camera_s << " s)";
  if (r.aborted) {
    line << ", ABORTED: " << r.reason;
    aborted_any_ = true;
  }
  std::cout << line.str() << std::endl;
}

StreamCounters AcquisitionNode::camera_counters() const {
  StreamCounters total = closed_camera_counters_;
  if (camera_) total += camera_->counters();
  return total;
}

void AcquisitionNode::publish_camera_counters() {
  const StreamCounters s = camera_counters();
  health_.set_counter("camera_completed", s.completed);
  health_.set_counter("camera_failures", s.failures);
  health_.set_counter("camera_underruns", s.underruns);
  health_.set_counter("camera_resent_packets", s.resent_packets);
  health_.set_counter("camera_missing_packets", s.missing_packets);
  health_.set_counter("camera_resend_requests", s.resend_requests);
  health_.set_counter("camera_grabbed", s.grabbed);
  health_.set_counter("camera_timeouts", s.timeouts);
  health_.set_counter("camera_incomplete", s.incomplete);
  health_.set_counter("camera_malformed", s.malformed);
  health_.set_counter("camera_dropped", s.dropped);
  health_.set_counter("camera_losses", camera_losses_);
  health_.set_counter("camera_reopens", camera_reopens_);
  // One meaning in both modes: sweeps sent whole, and sweeps (continuous: ramps) given up.
  if (continuous_) {
    health_.set_counter("sweeps_completed", continuous_->counters().sweeps);
    health_.set_counter("sweeps_aborted", continuous_->counters().ramps_aborted);
    return;
  }
  const AcquisitionCounters& c = core_.counters();
  health_.set_counter("sweeps_completed", c.sweeps_completed);
  health_.set_counter("sweeps_aborted", c.sweeps_aborted);
}

void AcquisitionNode::camera_lost() {
  if (!camera_) return;
  const std::string why = camera_->lost_reason();
  ++camera_losses_;
  closed_camera_counters_ += camera_->counters();
  camera_.reset();  // sends nothing more to it (AravisCamera::stop skips a lost camera)
  camera_lost_at_ = Clock::now();
  reopen_delay_ms_ = config_.camera.reopen_period_ms;
  reopen_attempts_ = 0;
  next_reopen_at_ = camera_lost_at_ + std::chrono::milliseconds(reopen_delay_ms_);
  if (config_.params.mode == AcquisitionMode::stepped)
    perform(core_.on_camera_health(false, "camera " + config_.camera.device + ": " + why, Clock::now()));
  else
    error("camera " + config_.camera.device + ": " + why);
  health_.set_state(msg::HEALTH_FAILED);  // after the core's error, which would have made it DEGRADED
  publish_camera_counters();
  health_.publish_now();
  log_warn("acquisition: camera lost, sweeps paused; reopening every ", reopen_delay_ms_, " ms (doubling to ",
           config_.camera.reopen_max_period_ms, ")");
}

bool AcquisitionNode::try_reopen_camera() {
  // Opening an absent camera blocks for a discovery timeout: it runs on its own thread, the loop goes on meanwhile.
  if (!reopening_.valid()) {
    if (Clock::now() < next_reopen_at_) return false;
    ++reopen_attempts_;
    reopening_ = std::async(std::launch::async, [settings = config_.camera] {
      auto camera = std::make_unique<AravisCamera>(settings);
      camera->start();
      return camera;
    });
    return false;
  }
  if (reopening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  try {
    camera_ = reopening_.get();
  } catch (const Error& e) {
    reopen_delay_ms_ = std::min(2 * reopen_delay_ms_, config_.camera.reopen_max_period_ms);
    next_reopen_at_ = Clock::now() + std::chrono::milliseconds(reopen_delay_ms_);
    if (reopen_attempts_ == 1) log_warn("acquisition: camera not back yet (", e.what(), ")");
    return false;
  }
  ++camera_reopens_;
  const double away_s = std::chrono::duration<double>(Clock::now() - camera_lost_at_).count();
  std::ostringstream line;
  line << "acquisition: camera back after " << std::fixed << std::setprecision(3) << away_s << " s (" << reopen_attempts_
       << " attempt(s)), sweeps resume";
  log_info(line.str());
  health_.set_state(msg::HEALTH_OK);
  publish_camera_counters();
  health_.publish_now();
  if (config_.params.mode == AcquisitionMode::stepped) perform(core_.on_camera_health(true, "", Clock::now()));
  return true;
}

void AcquisitionNode::error(const std::string& message) {
  health_.error(message);
  log_error("acquisition: ", message);
}

}  // namespace focusdepth
