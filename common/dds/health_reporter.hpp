#pragma once
// The ServiceHealth heartbeat every service publishes: counters and last error, once per period from its own
// thread, and once more (HEALTH_STOPPING) on destruction. Thread-safe: count from any callback.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dds/participant.hpp"

namespace focusdepth {

class HealthReporter {
 public:
  struct Snapshot {
    msg::HealthState state;
    std::uint64_t received, published, errors;
    std::string last_error;
  };

  HealthReporter(DdsParticipant& participant, std::string service, std::uint32_t instance,
                 std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  void count_received(std::uint64_t n = 1) { received_ += n; }
  void count_published(std::uint64_t n = 1) { published_ += n; }
  // One more error; `message` (naming what and where) becomes last_error. A HEALTH_OK service turns DEGRADED.
  void error(const std::string& message);
  void set_state(msg::HealthState state);
  void set_temperature_c(double celsius);
  void publish_now();  // an extra heartbeat, e.g. right after a state change
  Snapshot snapshot() const;

 private:
  void run();

  std::unique_ptr<Writer<msg::ServiceHealth>> writer_;
  const std::string service_;
  const std::uint32_t instance_;
  const std::chrono::milliseconds period_;
  std::atomic<std::uint64_t> received_{0}, published_{0}, errors_{0};
  mutable std::mutex mutex_;  // guards state_, last_error_, temperature_c_, stop_
  std::condition_variable wake_;
  msg::HealthState state_ = msg::HEALTH_STARTING;
  std::string last_error_;
  double temperature_c_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace focusdepth
