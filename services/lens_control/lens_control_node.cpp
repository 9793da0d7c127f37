#include "lens_control/lens_control_node.hpp"

#include <cmath>
#include <limits>
#include <thread>

#include "dds/stamp.hpp"
#include "program/log.hpp"

namespace focusdepth {

msg::LensStatus to_lens_status(const std::optional<LensErrorKind>& error) {
  if (!error) return msg::LENS_OK;
  switch (*error) {
    case LensErrorKind::timeout: return msg::LENS_TIMEOUT;
    case LensErrorKind::bad_reply: return msg::LENS_BAD_REPLY;
    case LensErrorKind::out_of_range: return msg::LENS_OUT_OF_RANGE;
    case LensErrorKind::temperature: return msg::LENS_TEMPERATURE;
    case LensErrorKind::not_connected: return msg::LENS_NOT_CONNECTED;
    case LensErrorKind::device_error: return msg::LENS_DEVICE_ERROR;
  }
  return msg::LENS_DEVICE_ERROR;
}

LensControlNode::LensControlNode(const DdsSettings& dds, const LensControlConfig& config, LensSession& lens)
    : config_(config),
      lens_(lens),
      participant_(dds, "lens_control"),
      health_(participant_, "lens_control", static_cast<std::uint32_t>(config.instance),
              std::chrono::milliseconds(static_cast<long>(config.health_period_s * 1000))),
      temperature_c_(std::numeric_limits<double>::quiet_NaN()) {
  state_writer_ = participant_.make_writer<msg::LensState>();
  {
    std::lock_guard lock(lens_mutex_);
    if (lens_.connected() || lens_.connect()) {
      const LensInfo& info = *lens_.info();
      log_info("lens_control: lens ", lens_.options().device, " firmware ", to_letter(info.firmware), " ",
               info.version.to_string(), " serial ", info.serial, ", focal power ", info.range.min_dpt, "..",
               info.range.max_dpt, " dpt");
      health_.set_state(msg::HEALTH_OK);
    } else {
      log_error("lens_control: ", lens_.last_error());
      health_.error(lens_.last_error());
      health_.set_state(msg::HEALTH_FAILED);
    }
  }
  command_reader_ = participant_.make_reader<msg::LensCommand>([this](const msg::LensCommand& c) { on_command(c); });
}

void LensControlNode::on_command(const msg::LensCommand& command) {
  health_.count_received();
  if (command.drive() == msg::LENS_DRIVE_TRIANGLE) {
    on_triangle(command);
    return;
  }
  LensApplyResult r;
  bool connected = false;
  {
    std::lock_guard lock(lens_mutex_);
    r = lens_.apply(command.target_power_dpt());
    connected = lens_.connected();
    triangle_asked_ = false;
  }
  msg::LensState s;
  s.stamp_ns(stamp_now_ns());
  s.sweep_id(command.sweep_id());
  s.plane_index(command.plane_index());
  s.target_power_dpt(command.target_power_dpt());
  s.applied_power_dpt(r.applied_dpt);
  s.settled(r.settled && !r.error);
  s.settle_time_s(r.settle_time_s);
  s.status(to_lens_status(r.error));
  s.message(r.message.substr(0, 160));
  s.temperature_c(temperature_c_);
  if (state_writer_->publish(s)) health_.count_published();
  if (r.error) {
    health_.error("sweep " + std::to_string(command.sweep_id()) + " plane " + std::to_string(command.plane_index()) +
                  ": " + r.message);
    if (!connected) health_.set_state(msg::HEALTH_FAILED);
    health_.publish_now();  // an error is news: do not wait for the next heartbeat
  } else {
    const auto snap = health_.snapshot();
    if (snap.state == msg::HEALTH_FAILED || snap.state == msg::HEALTH_STARTING) health_.set_state(msg::HEALTH_OK);
  }
}

void LensControlNode::on_triangle(const msg::LensCommand& command) {
  LensTriangleResult r;
  bool connected = false;
  {
    std::lock_guard lock(lens_mutex_);
    r = lens_.start_triangle(command.low_dpt(), command.high_dpt(), command.period_s());
    connected = lens_.connected();
    triangle_asked_ = !r.error;
  }
  msg::LensState s;
  s.stamp_ns(stamp_now_ns());
  s.sweep_id(command.sweep_id());
  s.plane_index(command.plane_index());
  s.target_power_dpt(std::numeric_limits<double>::quiet_NaN());
  s.applied_power_dpt(std::numeric_limits<double>::quiet_NaN());
  s.settled(!r.error);
  s.status(to_lens_status(r.error));
  s.message(r.message.substr(0, 160));
  s.temperature_c(temperature_c_);
  s.drive(r.error ? msg::LENS_DRIVE_POWER : msg::LENS_DRIVE_TRIANGLE);
  s.wave_origin_ns(r.origin_stamp_ns);
  s.low_dpt(r.applied.low_dpt);
  s.high_dpt(r.applied.high_dpt);
  s.period_s(r.applied.period_s);
  if (state_writer_->publish(s)) health_.count_published();
  if (r.error) {
    health_.error("triangle " + std::to_string(command.low_dpt()) + ".." + std::to_string(command.high_dpt()) +
                  " dpt: " + r.message);
    if (!connected) health_.set_state(msg::HEALTH_FAILED);
    health_.publish_now();
  } else {
    log_info("lens_control: triangle ", r.applied.low_dpt, "..", r.applied.high_dpt, " dpt, period ",
             r.applied.period_s * 1000.0, " ms (", r.applied.frequency_mhz, " mHz)");
  }
}

void LensControlNode::housekeeping() {
  std::lock_guard lock(lens_mutex_);
  if (!lens_.connected()) {
    if (lens_.connect()) {
      log_info("lens_control: reconnected to ", lens_.options().device);
      health_.set_state(msg::HEALTH_OK);
      health_.publish_now();  // the lens is back: whoever paused for it need not wait for the heartbeat
      if (triangle_asked_) announce_triangle_ended();
    } else {
      health_.error(lens_.last_error());
      health_.set_state(msg::HEALTH_FAILED);
      return;
    }
  }
  if (const auto t = lens_.read_temperature_c()) {
    temperature_c_ = *t;
    health_.set_temperature_c(*t);
  } else {
    health_.error(lens_.last_error());
    if (!lens_.connected()) health_.set_state(msg::HEALTH_FAILED);
  }
}

void LensControlNode::announce_triangle_ended() {
  triangle_asked_ = false;
  msg::LensState s;
  s.stamp_ns(stamp_now_ns());
  s.target_power_dpt(std::numeric_limits<double>::quiet_NaN());
  s.applied_power_dpt(std::numeric_limits<double>::quiet_NaN());
  s.status(msg::LENS_OK);
  s.message("reconnected: the triangle ended (focal-power mode)");
  s.temperature_c(temperature_c_);
  s.drive(msg::LENS_DRIVE_POWER);
  if (state_writer_->publish(s)) health_.count_published();
  log_info("lens_control: the triangle ended with the reconnect (announced)");
}

bool LensControlNode::link_lost() {
  std::lock_guard lock(lens_mutex_);
  if (!lens_.connected() || lens_.check_link()) return false;
  log_error("lens_control: ", lens_.last_error());
  health_.error(lens_.last_error());
  health_.set_state(msg::HEALTH_FAILED);
  health_.publish_now();
  return true;
}

void LensControlNode::run(const volatile std::sig_atomic_t& stop) {
  using clock = std::chrono::steady_clock;
  const auto health_period = std::chrono::duration<double>(config_.health_period_s);
  const auto reconnect_period = std::chrono::duration<double>(config_.reconnect_period_s);
  auto next = clock::now();
  while (stop == 0) {
    // A pulled cable is news at once (the port hangs up), not at the next heartbeat or command.
    if (link_lost()) next = clock::now() + std::chrono::duration_cast<clock::duration>(reconnect_period);
    if (clock::now() >= next) {
      housekeeping();
      const bool up = [&] {
        std::lock_guard lock(lens_mutex_);
        return lens_.connected();
      }();
      next = clock::now() + std::chrono::duration_cast<clock::duration>(up ? health_period : reconnect_period);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  health_.set_state(msg::HEALTH_STOPPING);
}

}  // namespace focusdepth
