// AcquisitionNode's continuous mode (acquisition.mode: continuous): ContinuousAcquisitionCore decides (the triangle
// asked for and confirmed, each ramp one sweep, a lens or camera loss aborting the ramp being collected and pausing);
// the node turns DDS samples and the free-running camera's frames into its events, and performs its actions
// (LensCommand, SweepInfo + FocalFrames, the camera started, frames kept, lines and errors). A vanished camera is
// closed and reopened with the doubling delay as in stepped mode, the core told each time. Not in this mode (yet):
// resending a lost worker's frames.
#include <algorithm>
#include <iostream>
#include <limits>

#include "acquisition/acquisition_node.hpp"
#include "camera/focal_frame_codec.hpp"
#include "dds/stamp.hpp"
#include "program/log.hpp"

namespace focusdepth {
namespace {

ContinuousSetup continuous_setup(const AcquisitionConfig& config) {
  ContinuousSetup s;
  s.params = config.params;
  s.low_dpt = s.high_dpt = config.plan.planes.front().power_dpt;
  for (const FocalPlane& plane : config.plan.planes) {
    s.low_dpt = std::min(s.low_dpt, plane.power_dpt);
    s.high_dpt = std::max(s.high_dpt, plane.power_dpt);
  }
  s.exposure_s = config.camera.exposure_us * 1e-6;
  s.frame_rate_hz = config.camera.frame_rate_hz.value_or(0);
  s.optics = TwoLensOptics(config.optics);
  return s;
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

std::deque<AcquisitionNode::Event> AcquisitionNode::take_events(Clock::time_point until) {
  std::deque<Event> events;
  std::unique_lock lock(mutex_);
  wake_.wait_until(lock, until, [this] { return !events_.empty(); });
  events.swap(events_);
  return events;
}

int AcquisitionNode::run_continuous(const std::atomic<bool>& stop) {
  wait_for_lens_control(stop);
  continuous_.emplace(continuous_setup(config_));
  ContinuousAcquisitionCore& core = *continuous_;
  health_.set_state(msg::HEALTH_OK);
  health_.publish_now();
  perform(core.start(Clock::now()));
  Clock::time_point counters_due = Clock::now();
  while (!stop && !core.finished()) {
    if (!camera_running_) {  // the workers, then the triangle confirmed, before the camera runs (start_camera)
      Clock::time_point wake_at = Clock::now() + std::chrono::milliseconds(50);
      if (auto d = core.next_deadline()) wake_at = std::min(wake_at, *d);
      take_continuous_events(wake_at);
      continue;
    }
    take_continuous_events(Clock::now());
    // Aravis' heartbeat may have found the camera gone between grabs; a lost one is reopened, then free-runs again.
    if (camera_ && camera_->lost()) {
      const std::string why = "camera " + config_.camera.device + ": " + camera_->lost_reason();
      camera_lost();
      perform(core.on_camera_health(false, why, Clock::now()));
    }
    if (!camera_) {
      wait_for_camera();
      continue;
    }
    grab_continuous();
    // Per frame the counters change, but ServiceHealth goes out once a health period: refresh them every 100 ms
    // rather than on every frame (up to the camera's 751 a second), and once more at the end.
    if (const auto now = Clock::now(); now >= counters_due) {
      publish_camera_counters();
      counters_due = now + std::chrono::milliseconds(100);
    }
  }
  if (!camera_running_) return stop ? 0 : 1;  // stopped, or failed, before the camera ran: no summary
  core.finish();
  kept_frames_.clear();
  frame_writer_->wait_for_acknowledgments(std::chrono::seconds(2));
  if (local_frames_) local_frames_->wait_for_acknowledgments(std::chrono::seconds(2));
  if (camera_) camera_->stop();
  publish_camera_counters();
  log_info("acquisition: ", core.summary(camera_losses_, camera_reopens_));
  log_zero_copy();
  health_.set_state(msg::HEALTH_STOPPING);
  return core.exit_status();
}

void AcquisitionNode::take_continuous_events(Clock::time_point until) {
  ContinuousAcquisitionCore& core = *continuous_;
  const std::deque<Event> events = take_events(until);
  const auto now = Clock::now();
  for (const Event& e : events) {
    if (const auto* w = std::get_if<WorkerReport>(&e)) {
      if (local_frames_) local_frames_->prepare(w->worker_id);
      perform(core.on_worker_report(*w, now));
    }
    if (std::holds_alternative<LivelinessLost>(e)) perform(core.on_worker_liveliness_lost(now));
    if (const auto* l = std::get_if<TriangleState>(&e)) perform(core.on_lens_state(*l, now));
    if (const auto* h = std::get_if<LensHealth>(&e)) perform(core.on_lens_health(h->ok, h->why, now));
  }
  perform(core.tick(now));
}

void AcquisitionNode::wait_for_camera() {
  if (try_reopen_camera()) perform(continuous_->on_camera_health(true, "", Clock::now()));
  publish_camera_counters();
  Clock::time_point wake_at = Clock::now() + std::chrono::milliseconds(50);
  if (!reopening_.valid()) wake_at = std::min(wake_at, next_reopen_at_);
  if (reopening_.valid()) wake_at = std::min(wake_at, Clock::now() + std::chrono::milliseconds(10));
  take_continuous_events(wake_at);
}

void AcquisitionNode::grab_continuous() {
  std::optional<GrabbedFrame> frame;
  try {
    frame = camera_->grab();  // free-running: drained while paused too, so no stale frame is taken on resume
  } catch (const Error& e) {  // a camera fault or a bad buffer: counted, the run goes on
    if (!camera_->lost()) error(std::string("grab: ") + e.what());  // a lost camera is reported by camera_lost
    return;
  }
  if (!frame) {
    continuous_->on_grab_timeout();
    return;
  }
  // Events that came during the grab (the lens lost meanwhile) count before this frame is placed.
  take_continuous_events(Clock::now());
  perform(continuous_->on_frame({frame->camera_timestamp_ns, frame->system_timestamp_ns}, Clock::now()), &*frame);
}

void AcquisitionNode::perform(const ContinuousAcquisitionCore::Actions& actions, const GrabbedFrame* frame) {
  using Kind = ContinuousAcquisitionAction::Kind;
  for (const ContinuousAcquisitionAction& a : actions) {
    switch (a.kind) {
      case Kind::request_triangle: request_triangle(a.request); break;
      case Kind::start_camera:
        camera_->start();
        publish_camera_counters();
        camera_running_ = true;
        break;
      case Kind::keep_frame:
        if (frame) keep_frame(a.key, *frame);
        break;
      case Kind::forget_frames: kept_frames_.erase(kept_frames_.begin(), kept_frames_.lower_bound(a.key)); break;
      case Kind::publish_sweep: publish_sweep(a.sweep); break;
      case Kind::report: std::cout << a.message << std::endl; break;
      case Kind::log: log_info("acquisition: ", a.message); break;
      case Kind::error:
      case Kind::fail: error(a.message); break;
      case Kind::done: break;
    }
  }
}

void AcquisitionNode::request_triangle(std::uint32_t request) {
  const ContinuousSetup& s = continuous_->setup();
  msg::LensCommand c;
  c.stamp_ns(stamp_now_ns());
  c.sweep_id(request);  // echoed in the LensState: which request it answers
  c.drive(msg::LENS_DRIVE_TRIANGLE);
  c.low_dpt(s.low_dpt);
  c.high_dpt(s.high_dpt);
  c.period_s(config_.params.period_s);
  c.target_power_dpt(std::numeric_limits<double>::quiet_NaN());
  if (lens_writer_->publish(c)) health_.count_published();
}

void AcquisitionNode::keep_frame(std::uint64_t key, const GrabbedFrame& frame) {
  msg::FocalFrame f;
  f.stamp_ns(stamp_now_ns());
  f.frame_id(frame.frame_id);
  f.exposure_us(config_.camera.exposure_us);
  try {
    set_focal_frame_pixels(f, frame.image());
    kept_frames_.emplace(key, std::move(f));
  } catch (const InputError& e) {
    error("frame " + std::to_string(frame.frame_id) + ": " + e.what());
    continuous_->on_frame_unkept(key);
  }
}

void AcquisitionNode::publish_sweep(const ContinuousSweep& sweep) {
  msg::SweepInfo info;
  info.stamp_ns(stamp_now_ns());
  info.sweep_id(sweep.sweep_id);
  info.plane_count(static_cast<std::uint32_t>(sweep.power_dpt.size()));
  info.plan_kind(msg::PLAN_EXPLICIT);
  info.subsampled(false);
  info.distance_m(sweep.distance_m);
  info.power_dpt(sweep.power_dpt);
  info.width(static_cast<std::uint32_t>(config_.camera.width));
  info.height(static_cast<std::uint32_t>(config_.camera.height));
  if (sweep_writer_->publish(info)) health_.count_published();
  std::vector<std::uint32_t> refused;
  for (const AddressedFrame& a : sweep.frames) {
    const std::string where = "sweep " + std::to_string(sweep.sweep_id) + " plane " + std::to_string(a.plane_index);
    auto it = kept_frames_.find(a.key);
    if (it == kept_frames_.end()) {
      error(where + ": frame not kept");
      refused.push_back(a.plane_index);
      continue;
    }
    msg::FocalFrame& f = it->second;
    f.sweep_id(sweep.sweep_id);
    f.plane_index(a.plane_index);
    f.power_dpt(sweep.power_dpt[a.plane_index - 1]);
    f.focus_distance_m(sweep.distance_m[a.plane_index - 1]);
    f.worker_id(a.worker_id);
    if (send_frame(f)) {
      health_.count_published();
    } else {
      error(where + ": FocalFrame refused");
      refused.push_back(a.plane_index);
    }
  }
  perform(continuous_->on_sweep_published(sweep.sweep_id, refused, Clock::now()));
}

}  // namespace focusdepth
