#pragma once
// A session with one Lens Driver, without DDS: connect (handshake), apply a target focal power (set, wait for the
// lens to settle, read back, compare), start the triangle, poll temperature, reconnect after the device went away.
// Every outcome is a LensApplyResult: a failed or missing reply is an error with its kind and message, never a silent
// success. Used by lens_control (behind DDS) and by `focusdepth lens` (directly). Not thread-safe: callers
// serialise calls.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "lens/lens_driver.hpp"
#include "lens/lens_transport.hpp"

namespace focusdepth {

// How to reach and drive the lens (lens_control's `lens_control:` section maps onto this; so do `focusdepth lens`'s
// options).
struct LensSessionOptions {
  std::string device;                        // serial path (/dev/ttyACM0, the emulator's pty), usb[:SERIAL] or auto
  std::optional<LensFirmware> firmware;      // nullopt: "auto", take the device's word
  double temperature_lower_c = 20.0;
  double temperature_upper_c = 60.0;
  double settle_time_s = 0.005;              // thesis: 5 ms per plane
  double reply_timeout_s = 0.1;
  int attempts = 3;                          // per exchange

  LensDriverOptions driver_options() const;
};

struct LensApplyResult {
  double target_dpt = 0;
  double applied_dpt;                        // read back; NaN if unknown
  bool settled = false;
  double settle_time_s = 0;                  // write -> confirmed read-back
  std::optional<LensErrorKind> error;        // nullopt = success
  std::string message;                       // what went wrong, naming device and command
};

// A triangle started (continuous sweep). origin_stamp_ns: when the device started it (system clock), taken as the
// middle of the exchange that sent MwQA (the device does not answer it): good to a fraction of a millisecond on a
// local port; acquisition's configured lag absorbs what is left.
struct LensTriangleResult {
  LensDriver::TriangleApplied applied;
  std::uint64_t origin_stamp_ns = 0;
  std::optional<LensErrorKind> error;
  std::string message;
};

class LensSession {
 public:
  using TransportFactory = std::function<std::unique_ptr<LensTransport>(const std::string& device)>;
  using Sleeper = std::function<void(std::chrono::duration<double>)>;

  // `open` makes the transport for options.device (open_lens_transport in lens_discovery.hpp for real devices: a
  // serial path, usb[:SERIAL] or auto); default sleeper: sleep_for.
  LensSession(LensSessionOptions options, TransportFactory open, Sleeper sleep = {});

  // Opens the device and runs the session start-up; on failure keeps the message in last_error() and returns false.
  bool connect();
  bool connected() const { return driver_ != nullptr; }
  const std::optional<LensInfo>& info() const { return info_; }
  const std::string& last_error() const { return last_error_; }
  LensErrorKind last_error_kind() const { return last_error_kind_; }

  // Applies one target. Not connected: tries to connect first (a failure is reported with its own kind: a lens
  // that answers with bad CRCs is bad_reply, a missing one not_connected). A timeout or lost device drops the session, so
  // the next call (or reconnect()) starts with a fresh handshake.
  LensApplyResult apply(double target_dpt);  // leaves a running triangle first
  // Starts the triangle (connecting first if needed); errors as for apply(). A reconnect ends it (open() enters
  // focal-power mode): triangle_running() then says false and the caller asks again.
  LensTriangleResult start_triangle(double low_dpt, double high_dpt, double period_s);
  bool triangle_running() const { return connected() && triangle_running_; }
  // Between commands: true while the session is up and its transport sees no hang-up. A lost link drops the
  // session (last_error() says so, kind not_connected), so the loss is known before the next command fails.
  bool check_link();
  // Reads the temperature; nullopt on failure (last_error() says why).
  std::optional<double> read_temperature_c();
  const LensSessionOptions& options() const { return options_; }

 private:
  void drop_session(const LensError& e);

  LensSessionOptions options_;
  TransportFactory open_;
  Sleeper sleep_;
  std::unique_ptr<LensTransport> transport_;
  std::unique_ptr<LensDriver> driver_;
  std::optional<LensInfo> info_;
  std::string last_error_;
  LensErrorKind last_error_kind_ = LensErrorKind::not_connected;
  bool triangle_running_ = false;
};

}  // namespace focusdepth
