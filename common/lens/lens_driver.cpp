#include "lens/lens_driver.hpp"

#include <algorithm>

namespace focusdepth {

LensDriver::LensDriver(LensTransport& transport, LensDriverOptions options)
    : transport_(transport), options_(std::move(options)) {
  options_.attempts = std::max(1, options_.attempts);
}

LensBytes LensDriver::exchange(const LensRequest& request) {
  std::string last_error;
  LensErrorKind last_kind = LensErrorKind::timeout;
  for (int attempt = 1; attempt <= options_.attempts; ++attempt) {
    if (attempt > 1) {
      ++retries_used_;
      transport_.discard_input();  // a late or corrupt reply must not be read as the next one
    }
    transport_.write(request.wire);
    if (request.reply_length() == 0) return {};
    LensBytes reply(request.reply_length());
    const std::size_t got = transport_.read(reply, options_.reply_timeout);
    if (got < reply.size()) {
      last_kind = LensErrorKind::timeout;
      last_error = got == 0 ? "no reply" : "short reply (" + std::to_string(got) + " of " +
                                               std::to_string(reply.size()) + " bytes)";
      continue;
    }
    try {
      return check_reply(request, reply);
    } catch (const LensError& e) {
      last_kind = e.kind();
      last_error = e.what();
    }
  }
  throw LensError(last_kind, "lens " + transport_.describe() + ": " + request.name + " failed " +
                                 std::to_string(options_.attempts) + " time(s), last: " + last_error);
}

void LensDriver::handshake() {
  const LensBytes wire(kHandshake.begin(), kHandshake.end());
  LensBytes reply(kHandshakeReply.size());
  std::string last;
  for (int attempt = 1; attempt <= options_.attempts; ++attempt) {
    if (attempt > 1) ++retries_used_;
    transport_.discard_input();
    transport_.write(wire);
    const std::size_t got = transport_.read(reply, options_.reply_timeout);
    if (got == reply.size() && std::equal(reply.begin(), reply.end(), kHandshakeReply.begin())) return;
    last = got == 0 ? "no reply" : "got [" + hex_bytes(std::span(reply).first(got)) + "]";
  }
  throw LensError(LensErrorKind::not_connected, "lens " + transport_.describe() + ": handshake 'Start' not " +
                                                    "answered 'Ready\\r\\n' in " + std::to_string(options_.attempts) +
                                                    " tries, last: " + last);
}

LensFirmware LensDriver::read_firmware_type() {
  firmware_ = parse_firmware_type(exchange(firmware_type_request()));
  return *firmware_;
}

FirmwareVersion LensDriver::read_firmware_version() { return parse_firmware_version(exchange(firmware_version_request())); }

std::string LensDriver::read_serial_number() { return parse_ascii8(exchange(serial_number_request())); }

LensFirmware LensDriver::firmware() const {
  if (!firmware_) {
    throw LensError(LensErrorKind::not_connected, "lens " + transport_.describe() + ": firmware type not read yet");
  }
  return *firmware_;
}

FocalPowerRange LensDriver::set_temperature_limits(double lower_c, double upper_c) {
  const FocalPowerRange r = parse_focal_power_range(exchange(temperature_limits_request(lower_c, upper_c)), firmware());
  // The range the lens guarantees within these temperatures; an "outside guaranteed range" bit is not an error
  // here (it describes the current state, which focal-power mode re-checks).
  check_lens_status(r.status & ~kStatusPowerOutsideGuaranteed, "PwTA");
  return r;
}

FocalPowerRange LensDriver::enter_focal_power_mode() {
  const FocalPowerRange r = parse_focal_power_range(exchange(focal_power_mode_request()), firmware());
  check_lens_status(r.status, "MwCA");
  range_ = r;
  return r;
}

LensMode LensDriver::read_mode() { return parse_mode(exchange(query_mode_request())); }

void LensDriver::check_in_range(double power_dpt, const char* what) const {
  if (!range_) {
    throw LensError(LensErrorKind::not_connected,
                    "lens " + transport_.describe() + ": " + what + " before focal-power mode was entered");
  }
  if (!(power_dpt >= range_->min_dpt && power_dpt <= range_->max_dpt)) {
    throw LensError(LensErrorKind::out_of_range, "lens " + transport_.describe() + ": " + what + " " +
                                                     std::to_string(power_dpt) + " dpt outside the lens's range [" +
                                                     std::to_string(range_->min_dpt) + ", " +
                                                     std::to_string(range_->max_dpt) + "] dpt");
  }
}

void LensDriver::set_focal_power(double power_dpt) {
  check_in_range(power_dpt, "focal power");
  exchange(set_focal_power_request(power_dpt, firmware()));
}

LensDriver::TriangleApplied LensDriver::start_triangle(double low_dpt, double high_dpt, double period_s) {
  check_in_range(low_dpt, "triangle low");
  check_in_range(high_dpt, "triangle high");
  const TriangleRequests t = triangle_requests(low_dpt, high_dpt, period_s, firmware());
  for (const LensRequest* r : {&t.upper, &t.lower, &t.frequency, &t.mode}) exchange(*r);
  // MwQA is not answered (assumed); should the device answer after all, MMA's first reply fails its echo check and
  // the retry starts from a discarded input.
  const LensMode mode = read_mode();
  if (mode != LensMode::triangle) {
    throw LensError(LensErrorKind::device_error, "lens " + transport_.describe() +
                                                     ": MwQA not taken, the device reports mode " +
                                                     std::to_string(static_cast<int>(mode)) + " (3 = triangle)");
  }
  return TriangleApplied{low_dpt, high_dpt, 1000.0 / t.frequency_mhz, t.frequency_mhz};
}

FocalPowerRange LensDriver::stop_triangle() {
  const FocalPowerRange r = enter_focal_power_mode();
  const LensMode mode = read_mode();
  if (mode != LensMode::focal_power) {
    throw LensError(LensErrorKind::device_error, "lens " + transport_.describe() +
                                                     ": MwCA not taken, the device reports mode " +
                                                     std::to_string(static_cast<int>(mode)) + " (5 = focal power)");
  }
  return r;
}

double LensDriver::read_focal_power() { return parse_focal_power(exchange(read_focal_power_request()), firmware()); }

double LensDriver::read_temperature_c() { return parse_temperature(exchange(temperature_request())); }

LensInfo LensDriver::open() {
  info_.reset();
  range_.reset();
  handshake();
  LensInfo info;
  info.firmware = read_firmware_type();
  if (options_.firmware && *options_.firmware != info.firmware) {
    throw LensError(LensErrorKind::device_error, "lens " + transport_.describe() + ": firmware type " +
                                                     std::string(1, to_letter(info.firmware)) + ", configured " +
                                                     std::string(1, to_letter(*options_.firmware)));
  }
  info.version = read_firmware_version();
  info.serial = read_serial_number();
  set_temperature_limits(options_.temperature_lower_c, options_.temperature_upper_c);
  info.range = enter_focal_power_mode();
  info_ = info;
  return info;
}

}  // namespace focusdepth
