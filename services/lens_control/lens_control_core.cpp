#include "lens_control_core.hpp"

#include <cmath>
#include <limits>
#include <thread>

#include "lens/lens_discovery.hpp"

namespace focusdepth {
namespace {

std::uint64_t system_now_ns() {  // the stamp convention of the IDL: system clock, ns since the epoch
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace

LensControlConfig LensControlConfig::from_yaml(YamlSection& s) {
  LensControlConfig c;
  c.device = s.require<std::string>("device");
  const std::string fw = s.choice("firmware", {"auto", "A", "B", "C", "E", "F"}, "auto");
  if (fw != "auto") c.firmware = lens_firmware_from_letter(fw[0]);
  if (s.has("temperature_limits_c")) {
    const auto limits = s.list<double>("temperature_limits_c", Range<double>{-40.0, 120.0});
    if (limits.size() != 2 || !(limits[0] < limits[1])) {
      s.fail("temperature_limits_c", "expected [lower, upper] with lower < upper");
    }
    c.temperature_lower_c = limits[0];
    c.temperature_upper_c = limits[1];
  }
  c.settle_time_s = s.get<double>("settle_time_s", c.settle_time_s, Range<double>{0.0, 1.0});
  c.reply_timeout_s = s.get<double>("reply_timeout_s", c.reply_timeout_s, Range<double>{0.001, 5.0});
  c.attempts = s.get<int>("attempts", c.attempts, Range<int>{1, 10});
  c.health_period_s = s.get<double>("health_period_s", c.health_period_s, Range<double>{0.05, 60.0});
  c.reconnect_period_s = s.get<double>("reconnect_period_s", c.reconnect_period_s, Range<double>{0.05, 600.0});
  c.instance = s.get<int>("instance", c.instance, Range<int>{0, 1 << 20});
  s.finish();
  return c;
}

LensDriverOptions LensControlConfig::driver_options() const {
  LensDriverOptions o;
  o.reply_timeout = std::chrono::milliseconds(static_cast<long>(std::ceil(reply_timeout_s * 1000)));
  o.attempts = attempts;
  o.firmware = firmware;
  o.temperature_lower_c = temperature_lower_c;
  o.temperature_upper_c = temperature_upper_c;
  return o;
}

LensControlCore::LensControlCore(LensControlConfig config, TransportFactory open, Sleeper sleep)
    : config_(std::move(config)), open_(std::move(open)), sleep_(std::move(sleep)) {
  if (!open_) open_ = [](const std::string& device) { return open_lens_transport(device); };
  if (!sleep_) sleep_ = [](std::chrono::duration<double> d) { std::this_thread::sleep_for(d); };
}

bool LensControlCore::connect() {
  driver_.reset();
  transport_.reset();
  info_.reset();
  triangle_running_ = false;
  try {
    transport_ = open_(config_.device);
    auto driver = std::make_unique<LensDriver>(*transport_, config_.driver_options());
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

void LensControlCore::drop_session(const LensError& e) {
  last_error_ = e.what();
  last_error_kind_ = e.kind();
  // A silent or vanished device may have reset: the next use starts over with a handshake.
  if (e.kind() == LensErrorKind::timeout || e.kind() == LensErrorKind::not_connected) {
    driver_.reset();
    transport_.reset();
  }
}

LensApplyResult LensControlCore::apply(double target_dpt) {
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
      sleep_(std::chrono::duration<double>(config_.settle_time_s));
      r.applied_dpt = driver_->read_focal_power();
      r.settled = std::abs(r.applied_dpt - target_dpt) <= LensDriver::kPowerResolutionDpt * 1.01;
    }
    r.settle_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!r.settled) {
      r.error = LensErrorKind::device_error;
      last_error_kind_ = LensErrorKind::device_error;
      r.message = "lens " + config_.device + ": at " + std::to_string(r.applied_dpt) + " dpt " +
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

LensTriangleResult LensControlCore::start_triangle(double low_dpt, double high_dpt, double period_s) {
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

bool LensControlCore::check_link() {
  if (!connected()) return false;
  if (transport_->link_up()) return true;
  drop_session(LensError(LensErrorKind::not_connected,
                         "lens " + transport_->describe() + ": link lost (device unplugged or port closed)"));
  return false;
}

std::optional<double> LensControlCore::read_temperature_c() {
  if (!connected()) return std::nullopt;
  try {
    return driver_->read_temperature_c();
  } catch (const LensError& e) {
    drop_session(e);
    return std::nullopt;
  }
}

}  // namespace focusdepth
