#pragma once
// lens_control's DDS side: LensCommand in, LensState out (one per command, with the applied value or the error),
// ServiceHealth heartbeat with the lens temperature. The LensSession does the work; this class only translates.
#include <atomic>
#include <csignal>
#include <memory>
#include <mutex>

#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "lens/lens_session.hpp"
#include "lens_control/lens_control_config.hpp"

namespace focusdepth {

msg::LensStatus to_lens_status(const std::optional<LensErrorKind>& error);

class LensControlNode {
 public:
  LensControlNode(const DdsSettings& dds, const LensControlConfig& config, LensSession& lens);
  // Watches the link (every 20 ms), reconnects and polls temperature every period until `stop` is set; returns then.
  void run(const volatile std::sig_atomic_t& stop);

 private:
  void on_command(const msg::LensCommand& command);
  void on_triangle(const msg::LensCommand& command);  // LENS_DRIVE_TRIANGLE: the LensState carries the waveform
  void housekeeping();
  // Checks the link between commands; on a loss reports it (ServiceHealth FAILED, published now) and returns true.
  bool link_lost();

  LensControlConfig config_;
  LensSession& lens_;
  std::mutex lens_mutex_;  // commands (listener thread) and housekeeping (run) share the device
  DdsParticipant participant_;
  HealthReporter health_;
  std::unique_ptr<Writer<msg::LensState>> state_writer_;
  std::unique_ptr<Reader<msg::LensCommand>> command_reader_;
  std::atomic<double> temperature_c_;  // written by housekeeping, read by command callbacks
  // A triangle was started and not left by a power command (guarded by lens_mutex_). A reconnect ends it (the
  // driver reopens in focal-power mode): then a LensState (sweep_id 0, drive POWER) says so, and whoever asked for
  // it (acquisition, continuous mode) asks again rather than reading powers off a waveform that is not running.
  bool triangle_asked_ = false;
  void announce_triangle_ended();  // with lens_mutex_ held
};

}  // namespace focusdepth
