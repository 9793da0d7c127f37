// The focus worker's node against malformed FocalFrame samples from a small test publisher: each is rejected and
// counted (WorkerStatus errors, ServiceHealth errors and last_error), nothing is published for it, the node keeps
// going, and a good frame still gives its FocusMeasure. Runs inside a loopback-only network namespace.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "focus_measure/focus_measure_node.hpp"

#include "../dds/local_test_settings.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

DdsSettings local_settings() { return local_test_settings(); }

msg::FocalFrame frame(std::uint32_t worker, std::uint32_t plane, std::uint32_t w, std::uint32_t h,
                      std::size_t bytes, std::uint8_t encoding = static_cast<std::uint8_t>(msg::MONO8)) {
  msg::FocalFrame f;
  f.worker_id(worker);
  f.sweep_id(7);
  f.plane_index(plane);
  f.width(w);
  f.height(h);
  f.encoding(encoding);
  cv::Mat noise(1, static_cast<int>(std::max<std::size_t>(bytes, 1)), CV_8U);
  cv::randu(noise, 0, 256);
  f.pixels().assign(noise.data, noise.data + bytes);
  return f;
}

template <class Pred>
bool eventually(Pred pred) {
  for (int i = 0; i < 1000 && !pred(); ++i) std::this_thread::sleep_for(10ms);
  return pred();
}

TEST(FocusMeasureNode, MalformedFramesAreCountedAndNothingIsPublishedForThem) {
  const DdsSettings settings = local_settings();
  DdsParticipant participant(settings, "test_publisher");
  std::mutex mutex;
  std::vector<msg::FocusMeasure> measures;
  msg::WorkerStatus status;
  msg::ServiceHealth health;
  auto measure_reader = participant.make_reader<msg::FocusMeasure>([&](const msg::FocusMeasure& m) {
    std::lock_guard lock(mutex);
    measures.push_back(m);
  });
  auto status_reader = participant.make_reader<msg::WorkerStatus>([&](const msg::WorkerStatus& s) {
    std::lock_guard lock(mutex);
    if (s.worker_id() == 0) status = s;
  });
  auto health_reader = participant.make_reader<msg::ServiceHealth>([&](const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex);
    if (h.service() == "focus_measure" && h.instance() == 0) health = h;
  });
  auto writer = participant.make_writer<msg::FocalFrame>();

  FocusWorkerConfig config;
  config.health_period_s = 0.05;
  FocusMeasureNode node(settings, 0, config, FocusMeasureParams{});
  ASSERT_TRUE(writer->wait_for_matched(1, 10s));
  ASSERT_TRUE(measure_reader->wait_for_matched(1, 10s));
  std::this_thread::sleep_for(300ms);  // let the node's reader match us back

  ASSERT_TRUE(writer->publish(frame(0, 1, 64, 48, 100)));           // size ≠ width × height
  ASSERT_TRUE(writer->publish(frame(0, 2, 0, 0, 0)));               // zero size
  ASSERT_TRUE(writer->publish(frame(0, 3, 64, 48, 64 * 48, 200)));  // encoding outside the IDL's enum
  ASSERT_TRUE(writer->publish(frame(1, 5, 64, 48, 64 * 48)));       // another worker's: never reaches this one
  ASSERT_TRUE(writer->publish(frame(0, 4, 64, 48, 64 * 48)));       // good

  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return status.processed() + status.errors() >= 4 && !measures.empty();
  }));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return health.errors() >= 3;
  }));
  std::this_thread::sleep_for(200ms);  // anything wrongly published would have arrived by now
  std::lock_guard lock(mutex);
  EXPECT_EQ(status.errors(), 3u);
  EXPECT_EQ(status.processed(), 1u);
  EXPECT_EQ(health.errors(), 3u);
  EXPECT_EQ(health.state(), msg::HEALTH_DEGRADED);
  const std::string last_error = health.last_error().to_string();
  EXPECT_NE(last_error.find("sweep 7 plane 3"), std::string::npos) << last_error;
  ASSERT_EQ(measures.size(), 1u);
  EXPECT_EQ(measures[0].plane_index(), 4u);
  EXPECT_EQ(measures[0].sweep_id(), 7u);
  EXPECT_EQ(measures[0].worker_id(), 0u);
  EXPECT_EQ(measures[0].values().size(), static_cast<std::size_t>(measures[0].width()) * measures[0].height());
}

}  // namespace
}  // namespace focusdepth
