#pragma once
// The ServiceHealth heartbeat every service publishes: counters and last error, once per period from its own
// thread, and once more (HEALTH_STOPPING) on destruction; every heartbeat carries the program's version. Thread-safe: count from any callback.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dds/participant.hpp"

namespace focusdepth {

class HealthReporter {
 public:
  struct Snapshot {
    msg::HealthState state;
    std::uint64_t received, published, errors;
    std::string last_error;
    std::vector<std::pair<std::string, std::uint64_t>> counters;  // set_counter's, in the order first set
  };

  static constexpr std::size_t kMaxCounters = 32;      // ServiceHealth.counters' bound
  static constexpr std::size_t kMaxCounterName = 32;   // HealthCounter.name's bound

  HealthReporter(DdsParticipant& participant, std::string service, std::uint32_t instance,
                 std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  void count_received(std::uint64_t n = 1) { received_ += n; }
  void count_published(std::uint64_t n = 1) { published_ += n; }
  // `n` more errors (one by default); `message` (naming what and where) becomes last_error. A HEALTH_OK service
  // turns DEGRADED.
  void error(const std::string& message, std::uint64_t n = 1);
  void set_state(msg::HealthState state);
  void set_temperature_c(double celsius);
  // A counter of the service's own, carried in every heartbeat from now on (ServiceHealth.counters). Throws
  // std::invalid_argument for a name longer than kMaxCounterName or a new name beyond kMaxCounters.
  void set_counter(const std::string& name, std::uint64_t value);
  void publish_now();  // an extra heartbeat, e.g. right after a state change
  Snapshot snapshot() const;

 private:
  void run();

  std::unique_ptr<Writer<msg::ServiceHealth>> writer_;
  const std::string service_;
  const std::uint32_t instance_;
  const std::chrono::milliseconds period_;
  std::atomic<std::uint64_t> received_{0}, published_{0}, errors_{0};
  mutable std::mutex mutex_;  // guards state_, last_error_, temperature_c_, counters_, stop_
  std::condition_variable wake_;
  msg::HealthState state_ = msg::HEALTH_STARTING;
  std::string last_error_;
  double temperature_c_;
  std::vector<std::pair<std::string, std::uint64_t>> counters_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace focusdepth
