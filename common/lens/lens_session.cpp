#include "lens/lens_session.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace focusdepth {
namespace {

std::uint64_t system_now_ns() {  // the stamp convention of the IDL: system clock, ns since the epoch
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace

LensDriverOptions LensSessionOptions::driver_options() const {
  LensDriverOptions o;
  o.reply_timeout = std::chrono::milliseconds(static_cast<long>(std::ceil(reply_timeout_s * 1000)));
  o.attempts = attempts;
  o.firmware = firmware;
  o.temperature_lower_c = temperature_lower_c;
  o.temperature_upper_c = temperature_upper_c;
  return o;
}

LensSession::LensSession(LensSessionOptions options, TransportFactory open, Sleeper sleep)
    : options_(std::move(options)), open_(std::move(open)), sleep_(std::move(sleep)) {
  if (!open_) throw std::invalid_argument("LensSession: no transport factory");
  if (!sleep_) sleep_ = [](std::chrono::duration<double> d) { std::this_thread::sleep_for(d); };
}

bool LensSession::connect() {
  driver_.reset();
  transport_.reset();
  info_.reset();
  triangle_running_ = false;
  try {
    transport_ = open_(options_.device);
    auto driver = std::make_unique<LensDriver>(*transport_, options_.driver_options());
    info_ = driver->open();
    driver_ = std::move(driver);
    last_error_.clear();
    return true;
  } catch (const LensError& e) {
    transport_.reset();
    last_error_ = e.what();
    last_error_kind_ = e.kind();
    return false;
  }
}

void LensSession::drop_session(const LensError& e) {
  last_error_ = e.what();
  last_error_kind_ = e.kind();
  // A silent or vanished device may have reset: the next use starts over with a handshake.
  if (e.kind() == LensErrorKind::timeout || e.kind() == LensErrorKind::not_connected) {
    driver_.reset();
    transport_.reset();
  }
}

LensApplyResult LensSession::apply(double target_dpt) {
  LensApplyResult r;
  r.target_dpt = target_dpt;
  r.applied_dpt = std::numeric_limits<double>::quiet_NaN();
  if (!connected() && !connect()) {
    r.error = last_error_kind_;
    r.message = last_error_;
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    if (triangle_running_) {
      driver_->stop_triangle();
      triangle_running_ = false;
    }
    driver_->set_focal_power(target_dpt);
    // The device does not answer PwDA: success is a read-back at the target after the settle time. One more
    // settle period is allowed for a slow lens before it counts as not settled.
    for (int wait = 0; wait < 2 && !r.settled; ++wait) {
      sleep_(std::chrono::duration<double>(options_.settle_time_s));
      r.applied_dpt = driver_->read_focal_power();
      r.settled = std::abs(r.applied_dpt - target_dpt) <= LensDriver::kPowerResolutionDpt * 1.01;
    }
    r.settle_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!r.settled) {
      r.error = LensErrorKind::device_error;
      last_error_kind_ = LensErrorKind::device_error;
      r.message = "lens " + options_.device + ": at " + std::to_string(r.applied_dpt) + " dpt " +
                  std::to_string(r.settle_time_s) + " s after setting " + std::to_string(target_dpt) + " dpt";
      last_error_ = r.message;
    }
  } catch (const LensError& e) {
    r.settle_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.error = e.kind();
    r.message = e.what();
    drop_session(e);
  }
  return r;
}

LensTriangleResult LensSession::start_triangle(double low_dpt, double high_dpt, double period_s) {
  LensTriangleResult r;
  if (!connected() && !connect()) {
    r.error = last_error_kind_;
    r.message = last_error_;
    return r;
  }
  try {
    const std::uint64_t before = system_now_ns();
    r.applied = driver_->start_triangle(low_dpt, high_dpt, period_s);
    const std::uint64_t after = system_now_ns();
    r.origin_stamp_ns = before + (after - before) / 2;
    triangle_running_ = true;
  } catch (const LensError& e) {
    r.error = e.kind();
    r.message = e.what();
    last_error_kind_ = e.kind();
    drop_session(e);
  }
  return r;
}

bool LensSession::check_link() {
  if (!connected()) return false;
  if (transport_->link_up()) return true;
  drop_session(LensError(LensErrorKind::not_connected,
                         "lens " + transport_->describe() + ": link lost (device unplugged or port closed)"));
  return false;
}

std::optional<double> LensSession::read_temperature_c() {
  if (!connected()) return std::nullopt;
  try {
    return driver_->read_temperature_c();
  } catch (const LensError& e) {
    drop_session(e);
    return std::nullopt;
  }
}

}  // namespace focusdepth
