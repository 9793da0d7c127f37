#include "dds/health_reporter.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "dds/stamp.hpp"
#include "program/version.hpp"

namespace focusdepth {
namespace {
// ServiceHealth.last_error is string<240>: a longer one would make the sample unserializable.
constexpr std::size_t kMaxErrorLength = 240;
}  // namespace

HealthReporter::HealthReporter(DdsParticipant& participant, std::string service, std::uint32_t instance,
                               std::chrono::milliseconds period)
    : writer_(participant.make_writer<msg::ServiceHealth>()),
      service_(std::move(service)),
      instance_(instance),
      period_(period),
      temperature_c_(std::numeric_limits<double>::quiet_NaN()) {
  thread_ = std::thread([this] { run(); });
}

HealthReporter::~HealthReporter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    state_ = msg::HEALTH_STOPPING;
  }
  wake_.notify_all();
  thread_.join();
  publish_now();
  // The last word of a stopping service must reach its monitors before the writer goes away with it.
  writer_->wait_for_acknowledgments(std::chrono::milliseconds(500));
}

void HealthReporter::error(const std::string& message, std::uint64_t n) {
  errors_ += n;
  std::lock_guard lock(mutex_);
  last_error_ = message.substr(0, kMaxErrorLength);
  if (state_ == msg::HEALTH_OK) state_ = msg::HEALTH_DEGRADED;
}

void HealthReporter::set_state(msg::HealthState state) {
  std::lock_guard lock(mutex_);
  state_ = state;
}

void HealthReporter::set_temperature_c(double celsius) {
  std::lock_guard lock(mutex_);
  temperature_c_ = celsius;
}

void HealthReporter::set_counter(const std::string& name, std::uint64_t value) {
  if (name.empty() || name.size() > kMaxCounterName) {
    throw std::invalid_argument("health counter name '" + name + "': 1 to " + std::to_string(kMaxCounterName) +
                                " characters");
  }
  std::lock_guard lock(mutex_);
  auto it = std::find_if(counters_.begin(), counters_.end(), [&](const auto& c) { return c.first == name; });
  if (it != counters_.end()) {
    it->second = value;
    return;
  }
  if (counters_.size() >= kMaxCounters) {
    throw std::invalid_argument("health counter '" + name + "': ServiceHealth carries at most " +
                                std::to_string(kMaxCounters));
  }
  counters_.emplace_back(name, value);
}

HealthReporter::Snapshot HealthReporter::snapshot() const {
  std::lock_guard lock(mutex_);
  return Snapshot{state_, received_.load(), published_.load(), errors_.load(), last_error_, counters_};
}

void HealthReporter::publish_now() {
  msg::ServiceHealth h;
  h.service(service_.substr(0, 32));
  h.instance(instance_);
  h.stamp_ns(stamp_now_ns());
  h.received(received_.load());
  h.published(published_.load());
  h.errors(errors_.load());
  h.version(kVersion);
  {
    std::lock_guard lock(mutex_);
    h.state(state_);
    h.last_error(last_error_);
    h.temperature_c(temperature_c_);
    for (const auto& [name, value] : counters_) {
      msg::HealthCounter c;
      c.name(name);
      c.value(value);
      h.counters().push_back(c);
    }
  }
  writer_->publish(h);
}

void HealthReporter::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    publish_now();
    lock.lock();
    wake_.wait_for(lock, period_, [this] { return stop_; });
  }
}

}  // namespace focusdepth
