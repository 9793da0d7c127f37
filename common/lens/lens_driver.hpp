#pragma once
// A session with one Lens Driver 4 over any LensTransport: handshake, identification, temperature limits,
// focal-power mode, then set/read focal power and temperature. Every exchange is retried a bounded number of times
// on a timeout, short read, bad CRC or bad echo; after that it throws a LensError saying what and how often.
// Not thread-safe: one caller at a time.
#include <chrono>
#include <optional>
#include <string>

#include "lens/lens_protocol.hpp"
#include "lens/lens_transport.hpp"

namespace focusdepth {

struct LensDriverOptions {
  std::chrono::milliseconds reply_timeout{100};
  int attempts = 3;                            // tries per exchange (>= 1)
  std::optional<LensFirmware> firmware{};      // expected type; nullopt = take what `H` says
  double temperature_lower_c = 20.0;           // user range, sent with PwTA before focal-power mode
  double temperature_upper_c = 60.0;
};

struct LensInfo {
  LensFirmware firmware = LensFirmware::A;
  FirmwareVersion version;
  std::string serial;
  FocalPowerRange range;   // from entering focal-power mode: what the lens can do now
};

class LensDriver {
 public:
  LensDriver(LensTransport& transport, LensDriverOptions options = {});

  // The whole start-up: handshake, H, V, X, PwTA, MwCA. Throws LensError on any failure (a firmware type other
  // than options.firmware is device_error; status bits are their own errors).
  LensInfo open();

  void handshake();
  LensFirmware read_firmware_type();
  FirmwareVersion read_firmware_version();
  std::string read_serial_number();
  FocalPowerRange set_temperature_limits(double lower_c, double upper_c);
  FocalPowerRange enter_focal_power_mode();
  LensMode read_mode();

  // Sends PwDA. A target outside the range from enter_focal_power_mode() is refused (out_of_range), never clamped.
  // The device does not answer PwDA: confirm with read_focal_power() after the lens settled.
  void set_focal_power(double power_dpt);
  double read_focal_power();
  double read_temperature_c();

  // Continuous sweep: the signal generator runs a triangle low -> high -> low with the given period (PwUA, PwLA,
  // PwFA, MwQA; see triangle_requests() for what of that is assumed). low and high must lie in the range from
  // enter_focal_power_mode() (out_of_range, nothing sent otherwise). The mode is confirmed with MMA: a device still
  // in another mode is device_error. Returns the period actually applied (the frequency is sent in whole mHz).
  struct TriangleApplied {
    double low_dpt = 0, high_dpt = 0, period_s = 0;
    std::uint32_t frequency_mhz = 0;
  };
  TriangleApplied start_triangle(double low_dpt, double high_dpt, double period_s);
  // Back to focal-power mode (MwCA, confirmed with MMA); set_focal_power() works again afterwards.
  FocalPowerRange stop_triangle();

  bool is_open() const { return info_.has_value(); }
  const std::optional<LensInfo>& info() const { return info_; }
  LensFirmware firmware() const;  // throws if unknown yet
  // One count of focal power on the wire (1/200 dpt): the tolerance of a read-back comparison.
  static constexpr double kPowerResolutionDpt = 1.0 / 200.0;

  int retries_used() const { return retries_used_; }  // extra attempts so far (for health counters)

 private:
  LensBytes exchange(const LensRequest& request);
  void check_in_range(double power_dpt, const char* what) const;  // throws not_connected / out_of_range

  LensTransport& transport_;
  LensDriverOptions options_;
  std::optional<LensFirmware> firmware_;
  std::optional<FocalPowerRange> range_;
  std::optional<LensInfo> info_;
  int retries_used_ = 0;
};

}  // namespace focusdepth
