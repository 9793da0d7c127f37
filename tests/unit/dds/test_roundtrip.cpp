// Publisher -> subscriber inside one process, over each transport profile of deploy/dds (the test binary runs in
// a loopback-only network namespace; see CMakeLists.txt). Frames reach only the worker they are addressed to.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/stamp.hpp"

#include "local_test_settings.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

// A domain of its own per test process: shared memory reaches across network namespaces, and other test runs on
// this machine must not see our samples.
DdsSettings settings_for(const std::string& profile) { return local_test_settings(profile); }

msg::FocalFrame frame(std::uint32_t worker, std::uint32_t plane, int width, int height) {
  msg::FocalFrame f;
  f.worker_id(worker);
  f.stamp_ns(stamp_now_ns());
  f.sweep_id(1);
  f.plane_index(plane);
  f.focus_distance_m(0.5 + plane);
  f.width(static_cast<std::uint32_t>(width));
  f.height(static_cast<std::uint32_t>(height));
  f.encoding(static_cast<std::uint8_t>(msg::MONO8));
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>((i * 7 + plane) & 0xFF);
  f.pixels(std::move(px));
  return f;
}

struct Received {
  std::mutex mutex;
  std::vector<msg::FocalFrame> frames;
  void add(const msg::FocalFrame& f) {
    std::lock_guard lock(mutex);
    frames.push_back(f);
  }
  std::size_t size() {
    std::lock_guard lock(mutex);
    return frames.size();
  }
};

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

// The worker content filter end to end: each of two filtered readers gets exactly the frames addressed to it.
void expect_frames_reach_only_their_worker(const DdsSettings& settings) {
  DdsParticipant publisher_side(settings, "test_acquisition");
  DdsParticipant worker_side(settings, "test_workers");
  Received one, two;
  auto reader1 = worker_side.make_reader<msg::FocalFrame>([&](const msg::FocalFrame& f) { one.add(f); },
                                                          ReaderOptions{.worker_id = 1});
  auto reader2 = worker_side.make_reader<msg::FocalFrame>([&](const msg::FocalFrame& f) { two.add(f); },
                                                          ReaderOptions{.worker_id = 2});
  auto writer = publisher_side.make_writer<msg::FocalFrame>();
  ASSERT_TRUE(writer->wait_for_matched(2, 10s));

  const int w = 640, h = 480;  // a full VGA frame: fragmented over UDP, one SHM buffer otherwise
  const std::vector<std::uint32_t> workers{1, 2, 1, 1, 2};
  for (std::size_t i = 0; i < workers.size(); ++i) {
    ASSERT_TRUE(writer->publish(frame(workers[i], static_cast<std::uint32_t>(i + 1), w, h)));
  }
  ASSERT_TRUE(wait_until([&] { return one.size() >= 3 && two.size() >= 2; }, 10s))
      << "worker 1 got " << one.size() << ", worker 2 got " << two.size();
  EXPECT_TRUE(writer->wait_for_acknowledgments(5s));
  std::this_thread::sleep_for(100ms);  // anything misrouted would have arrived by now
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 2u);
  const std::vector<std::uint32_t> planes1{1, 3, 4}, planes2{2, 5};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(one.frames[i].worker_id(), 1u);
    EXPECT_EQ(one.frames[i].plane_index(), planes1[i]);
    EXPECT_EQ(one.frames[i].pixels(), frame(1, planes1[i], w, h).pixels());
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(two.frames[i].worker_id(), 2u);
    EXPECT_EQ(two.frames[i].plane_index(), planes2[i]);
  }
}

TEST_P(RoundTrip, FocalFramesReachOnlyTheirWorker) { expect_frames_reach_only_their_worker(settings_for(GetParam())); }


TEST_P(RoundTrip, TransientLocalReachesALateReader) {
  DdsParticipant writer_side(settings_for(GetParam()), "test_sweep_writer");
  auto writer = writer_side.make_writer<msg::SweepInfo>();
  msg::SweepInfo info;
  info.sweep_id(42);
  info.plane_count(3);
  info.plan_kind(msg::PLAN_UNIFORM_DIOPTERS);
  info.distance_m({0.5, 1.0, 10.0});
  info.power_dpt({2.0, 1.0, 0.1});
  ASSERT_TRUE(writer->publish(info));

  DdsParticipant reader_side(settings_for(GetParam()), "test_sweep_reader");
  auto reader = reader_side.make_reader<msg::SweepInfo>(nullptr);  // polling
  ASSERT_TRUE(reader->wait_for_matched(1, 10s));
  ASSERT_TRUE(reader->wait_for_data(10s));
  msg::SweepInfo got;
  ASSERT_TRUE(reader->take(got));
  EXPECT_EQ(got.sweep_id(), 42u);
  EXPECT_EQ(got.plan_kind(), msg::PLAN_UNIFORM_DIOPTERS);
  EXPECT_EQ(got.distance_m(), info.distance_m());
  EXPECT_FALSE(reader->take(got));
}

TEST_P(RoundTrip, LivelinessLossIsReported) {
  DdsParticipant reader_side(settings_for(GetParam()), "test_depth_reader");
  std::atomic<int> alive{-1};
  std::atomic<int> samples{0};
  auto reader = reader_side.make_reader<msg::DepthMap>(
      [&](const msg::DepthMap&) { ++samples; },
      ReaderOptions{.on_liveliness_changed = [&](int n) { alive = n; }});
  {
    DdsParticipant writer_side(settings_for(GetParam()), "test_depth_writer");
    auto writer = writer_side.make_writer<msg::DepthMap>();
    ASSERT_TRUE(writer->wait_for_matched(1, 10s));
    msg::DepthMap m;
    m.sweep_id(1);
    m.width(2);
    m.height(1);
    m.depth({1.0f, std::numeric_limits<float>::quiet_NaN()});
    m.confidence({0.9f, 0.0f});
    ASSERT_TRUE(writer->publish(m));
    ASSERT_TRUE(wait_until([&] { return samples.load() == 1 && alive.load() == 1; }, 10s));
  }
  // The writer's participant is gone: its liveliness must be lost (removed), not silently kept.
  EXPECT_TRUE(wait_until([&] { return alive.load() == 0; }, 10s));
}

// Discovery is asymmetric: the writer may see the reader matched before the reader sees the writer. A sample
// published at that moment must still arrive (over data sharing it did not, so data sharing is off).
template <class Msg>
void expect_publish_right_after_match_arrives(const char* profile) {
  for (std::uint32_t round = 0; round < 4; ++round) {
    DdsParticipant reader_side(settings_for(profile), "test_reader");
    std::atomic<int> got{0};
    auto reader = reader_side.make_reader<Msg>([&](const Msg& m) {
      if (m.sweep_id() == round) ++got;
    });
    DdsParticipant writer_side(settings_for(profile), "test_writer");
    auto writer = writer_side.make_writer<Msg>();
    ASSERT_TRUE(writer->wait_for_matched(1, 10s));
    Msg m;
    m.sweep_id(round);
    ASSERT_TRUE(writer->publish(m));
    EXPECT_TRUE(wait_until([&] { return got.load() == 1; }, 10s)) << Msg().sweep_id() << " round " << round;
  }
}

TEST_P(RoundTrip, APublishRightAfterMatchIsNotLost) {
  expect_publish_right_after_match_arrives<msg::LensCommand>(GetParam());
  expect_publish_right_after_match_arrives<msg::FocalFrame>(GetParam());
  expect_publish_right_after_match_arrives<msg::DepthMap>(GetParam());
}

TEST(Writer, RefusesSamplesBeyondTheIdlBounds) {
  DdsParticipant participant(settings_for("local.xml"), "test_bounds");
  auto writer = participant.make_writer<msg::FocalFrame>();
  msg::FocalFrame f = frame(1, 1, 1280, 1024);  // exactly the bound: fine
  EXPECT_TRUE(writer->publish(f)) << writer->last_error();
  f.pixels().push_back(0);
  EXPECT_FALSE(writer->publish(f));
  EXPECT_NE(writer->last_error().find("focusdepth/FocalFrame: sample of"), std::string::npos) << writer->last_error();
}

INSTANTIATE_TEST_SUITE_P(Profiles, RoundTrip, ::testing::Values("local.xml", "loopback.xml"),
                         [](const auto& info) {
                           const std::string file(info.param);
                           return file.substr(0, file.find('.'));
                         });

// Under ROS 2 names the topics are rt/focusdepth/<snake_case> with the type focusdepth::msg::dds_::<Type>_, and the
// worker filter (which checks the type name) still routes the frames.
// A suite of its own, instantiated after Profiles so it runs last: loopback.xml's discovery probes 64 participant ids
// and ids are not reused within a process, so participants made earlier would push the Profiles suite's last
// loopback ones out of reach.
class RoundTripRos2Naming : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTripRos2Naming, FocalFramesReachOnlyTheirWorker) {
  DdsSettings settings = settings_for(GetParam());
  settings.naming = DdsNaming::ros2;
  expect_frames_reach_only_their_worker(settings);
}

TEST_P(RoundTripRos2Naming, TypesCarryTheRos2NamesAndDoNotMeetNativeOnes) {
  DdsSettings ros2 = settings_for(GetParam());
  ros2.naming = DdsNaming::ros2;
  DdsParticipant ros2_side(ros2, "test_ros2_names");
  DdsParticipant native_side(settings_for(GetParam()), "test_native_names");
  auto ros2_writer = ros2_side.make_writer<msg::DepthMap>();
  auto native_reader = native_side.make_reader<msg::DepthMap>([](const msg::DepthMap&) {});
  // (The topic names themselves are what test_interop_ros2.sh's Cyclone peer subscribes to.)
  EXPECT_NE(ros2_side.native().find_type("focusdepth::msg::dds_::DepthMap_").get(), nullptr);
  EXPECT_EQ(ros2_side.native().find_type("focusdepth::msg::DepthMap").get(), nullptr);
  EXPECT_FALSE(ros2_writer->wait_for_matched(1, 1s)) << "a native reader matched a ROS 2-named writer";
}

INSTANTIATE_TEST_SUITE_P(Loopback, RoundTripRos2Naming, ::testing::Values("loopback.xml"));

}  // namespace
}  // namespace focusdepth
