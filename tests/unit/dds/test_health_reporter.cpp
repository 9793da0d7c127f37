// HealthReporter publishes heartbeats with its counters, turns DEGRADED on an error, and says STOPPING last.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "dds/health_reporter.hpp"
#include "program/version.hpp"

#include "local_test_settings.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

DdsSettings local_settings() { return local_test_settings(); }

TEST(HealthReporter, HeartbeatsCarryCountersAndState) {
  DdsParticipant participant(local_settings(), "test_health");
  std::mutex mutex;
  std::vector<msg::ServiceHealth> got;
  auto reader = participant.make_reader<msg::ServiceHealth>([&](const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex);
    got.push_back(h);
  });
  auto last = [&] {
    std::lock_guard lock(mutex);
    return got.empty() ? msg::ServiceHealth{} : got.back();
  };
  auto wait_for = [&](auto pred) {
    for (int i = 0; i < 400 && !pred(last()); ++i) std::this_thread::sleep_for(10ms);
    return pred(last());
  };
  {
    HealthReporter health(participant, "lens_control", 2, 50ms);
    EXPECT_TRUE(wait_for([](const msg::ServiceHealth& h) { return h.service() == "lens_control"; }));
    EXPECT_EQ(last().instance(), 2u);
    EXPECT_EQ(last().version(), kVersion);  // the build's project(VERSION)
    EXPECT_EQ(last().state(), msg::HEALTH_STARTING);
    health.set_state(msg::HEALTH_OK);
    health.count_received(3);
    health.count_published();
    EXPECT_TRUE(wait_for([](const msg::ServiceHealth& h) { return h.state() == msg::HEALTH_OK && h.received() == 3; }));
    EXPECT_EQ(last().published(), 1u);
    health.error("lens: no reply to PwDA within 3 tries");
    EXPECT_TRUE(wait_for([](const msg::ServiceHealth& h) { return h.errors() == 1; }));
    EXPECT_EQ(last().state(), msg::HEALTH_DEGRADED);
    EXPECT_EQ(last().last_error(), "lens: no reply to PwDA within 3 tries");
    health.error(std::string(1000, 'x'));  // longer than the IDL bound: cut, not dropped
    EXPECT_TRUE(wait_for([](const msg::ServiceHealth& h) { return h.errors() == 2; }));
    EXPECT_EQ(last().last_error().size(), 240u);
  }
  EXPECT_TRUE(wait_for([](const msg::ServiceHealth& h) { return h.state() == msg::HEALTH_STOPPING; }));
}

// A service's own counters travel by name in every heartbeat; a second set of a name updates it in place.
TEST(HealthReporter, NamedCountersAreCarriedAndUpdated) {
  DdsParticipant participant(local_settings(), "test_health_counters");
  std::mutex mutex;
  std::vector<msg::ServiceHealth> got;
  auto reader = participant.make_reader<msg::ServiceHealth>([&](const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex);
    got.push_back(h);
  });
  auto counter_of = [&](const std::string& name) -> long long {
    std::lock_guard lock(mutex);
    if (got.empty()) return -1;
    for (const msg::HealthCounter& c : got.back().counters()) {
      if (c.name() == name) return static_cast<long long>(c.value());
    }
    return -1;
  };
  auto wait_for = [&](const std::string& name, long long value) {
    for (int i = 0; i < 400 && counter_of(name) != value; ++i) std::this_thread::sleep_for(10ms);
    return counter_of(name) == value;
  };
  HealthReporter health(participant, "acquisition", 0, 50ms);
  health.set_counter("camera_completed", 7);
  health.set_counter("camera_losses", 1);
  EXPECT_TRUE(wait_for("camera_completed", 7));
  EXPECT_TRUE(wait_for("camera_losses", 1));
  health.set_counter("camera_completed", 9);
  EXPECT_TRUE(wait_for("camera_completed", 9));
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(got.back().counters().size(), 2u);
  }
  const HealthReporter::Snapshot s = health.snapshot();
  ASSERT_EQ(s.counters.size(), 2u);
  EXPECT_EQ(s.counters[0].first, "camera_completed");
  EXPECT_EQ(s.counters[0].second, 9u);
  EXPECT_THROW(health.set_counter(std::string(33, 'n'), 1), std::invalid_argument);
  for (std::size_t i = 2; i < HealthReporter::kMaxCounters; ++i) health.set_counter(std::to_string(i) + "_c", i);
  EXPECT_THROW(health.set_counter("one_too_many", 1), std::invalid_argument);
  health.set_counter("camera_losses", 2);  // an existing name still updates at the bound
  EXPECT_TRUE(wait_for("camera_losses", 2));
}

}  // namespace
}  // namespace focusdepth
