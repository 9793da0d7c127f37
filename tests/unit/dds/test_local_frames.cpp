// Zero-copy FocalFrame (dds: zero_copy) between two participants: a frame source addresses a worker over its
// local topic only after the worker's data-sharing reader echoed the source's probe, so a reader that joins after
// the writer exists (the late joiner that data sharing alone would leave silently short) still gets every frame,
// in place and intact.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "dds/local_frame_receiver.hpp"
#include "dds/local_frame_sender.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "dds/unaligned_field.hpp"

#include "local_test_settings.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

msg::FocalFrame frame(std::uint32_t worker, std::uint32_t plane) {
  msg::FocalFrame f;
  f.worker_id(worker);
  f.sweep_id(7);
  f.plane_index(plane);
  f.stamp_ns(1000 + plane);
  f.focus_distance_m(0.5 + 0.25 * plane);
  f.width(64);
  f.height(32);
  f.encoding(0);  // MONO8
  std::vector<std::uint8_t> px(64 * 32);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>((i * 13 + plane) & 0xFF);
  f.pixels(std::move(px));
  return f;
}

TEST(LocalFrames, ALateReaderIsAddressedOnlyOnceItEchoedAndThenGetsEveryFrameInPlace) {
  ASSERT_TRUE(kIntraprocessOff);
  DdsSettings settings = local_test_settings();
  settings.zero_copy = true;
  DdsParticipant source(settings, "replay");
  LocalFrameSender sender(source);
  sender.prepare(3);
  // No reader yet: nothing goes over the local topic, the caller keeps the sequence topic.
  EXPECT_FALSE(sender.publish(frame(3, 1)));
  EXPECT_FALSE(sender.ready(3));

  DdsParticipant worker(settings, "focus_measure_3");
  LocalFrameReceiver receiver(worker, 3, [] {});
  // The probes reach the receiver only when taken: take on a thread of its own, as the operator does.
  std::mutex got_mutex;
  std::vector<msg::FocalFrame> got;
  std::atomic<bool> torn{false};
  std::atomic<bool> stop{false};
  std::thread taker([&] {
    while (!stop) {
      const auto intact = receiver.take([&](const msg::FocalFrameLocal& f) {
        msg::FocalFrame copy;
        copy.sweep_id(f.sweep_id());
        copy.plane_index(f.plane_index());
        copy.stamp_ns(load_unaligned<std::uint64_t>(f.stamp_ns()));  // the 64-bit fields: idl/focusdepth_local.idl
        copy.focus_distance_m(load_unaligned<double>(f.focus_distance_m()));
        copy.pixels(std::vector<std::uint8_t>(f.pixels().begin(), f.pixels().begin() + f.pixel_bytes()));
        std::lock_guard lock(got_mutex);
        got.push_back(std::move(copy));
      });
      if (intact && !*intact) torn = true;
      if (!intact) std::this_thread::sleep_for(2ms);
    }
  });
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!sender.ready(3) && std::chrono::steady_clock::now() < until) {
    sender.prepare(3);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(sender.ready(3)) << "the receiver never echoed a probe";
  for (std::uint32_t plane = 1; plane <= 6; ++plane) EXPECT_TRUE(sender.publish(frame(3, plane))) << plane;
  const auto received = [&] {
    std::lock_guard lock(got_mutex);
    return got.size();
  };
  while (received() < 6 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  stop = true;
  taker.join();
  ASSERT_EQ(got.size(), 6u);
  EXPECT_FALSE(torn);
  for (std::uint32_t plane = 1; plane <= 6; ++plane) {
    EXPECT_EQ(got[plane - 1].plane_index(), plane);
    EXPECT_EQ(got[plane - 1].sweep_id(), 7u);
    EXPECT_EQ(got[plane - 1].stamp_ns(), 1000u + plane);
    EXPECT_EQ(got[plane - 1].focus_distance_m(), 0.5 + 0.25 * plane);
    EXPECT_EQ(got[plane - 1].pixels(), frame(3, plane).pixels()) << plane;
  }
  EXPECT_EQ(sender.frames_sent(), 6u);
  EXPECT_EQ(sender.failures(), 0u);
  EXPECT_EQ(receiver.frames(), 6u);
  EXPECT_FALSE(sender.ready(0));  // never answered: stays on the sequence topic
}

DdsSettings zero_copy_settings() {
  DdsSettings settings = local_test_settings();
  settings.zero_copy = true;
  return settings;
}

// Takes frames on a thread of its own, as the operator does, one per `pace` (a busy worker); keeps their planes.
class Taker {
 public:
  Taker(LocalFrameReceiver& receiver, std::chrono::milliseconds pace)
      : thread_([this, &receiver, pace] { run(receiver, pace); }) {}
  ~Taker() {
    stop_ = true;
    thread_.join();
  }
  std::vector<std::uint32_t> planes() const {
    std::lock_guard lock(mutex_);
    return planes_;
  }
  bool wait_for(std::size_t n, std::chrono::seconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (planes().size() < n && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
    return planes().size() >= n;
  }

 private:
  void run(LocalFrameReceiver& receiver, std::chrono::milliseconds pace) {
    while (!stop_) {
      const auto intact = receiver.take([&](const msg::FocalFrameLocal& f) {
        std::lock_guard lock(mutex_);
        planes_.push_back(f.plane_index());
      });
      std::this_thread::sleep_for(intact ? pace : 2ms);
    }
  }

  mutable std::mutex mutex_;
  std::vector<std::uint32_t> planes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: runs on the rest
};

// More frames to one worker than the local history holds (the whole ramp of a continuous sweep, or a replay
// --window above it), faster than the worker takes them: the sender waits for room, or leaves a frame to the
// sequence topic, but never writes over a frame the worker has not taken.
TEST(LocalFrames, ABurstBeyondTheHistoryLosesNoFrame) {
  ASSERT_TRUE(kIntraprocessOff);
  DdsParticipant source(zero_copy_settings(), "replay");
  DdsParticipant worker(zero_copy_settings(), "focus_measure_3");
  LocalFrameSender sender(source);
  LocalFrameReceiver receiver(worker, 3, [] {});
  Taker taker(receiver, 20ms);
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!sender.ready(3) && std::chrono::steady_clock::now() < until) {
    sender.prepare(3);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(sender.ready(3)) << "the receiver never echoed a probe";
  constexpr int kBurst = 3 * topic::local::kFocalFrame.history_depth + 6;
  std::vector<std::uint32_t> local;
  for (std::uint32_t plane = 1; plane <= kBurst; ++plane) {
    if (sender.publish(frame(3, plane))) local.push_back(plane);
  }
  EXPECT_EQ(sender.frames_sent() + sender.overflows(), static_cast<std::uint64_t>(kBurst));
  EXPECT_GT(local.size(), static_cast<std::size_t>(topic::local::kFocalFrame.history_depth));  // it waited
  ASSERT_TRUE(taker.wait_for(local.size(), 20s)) << taker.planes().size() << " of " << local.size();
  EXPECT_EQ(taker.planes(), local);
  EXPECT_EQ(receiver.lost(), 0u);
  EXPECT_EQ(receiver.torn(), 0u);
  EXPECT_EQ(sender.failures(), 0u);
}

// Frames the writer's history dropped before the worker took them show as a gap in their serials, counted as
// lost; a new probe starts the serials again.
TEST(LocalFrames, AGapInTheSerialsIsCountedAsLost) {
  ASSERT_TRUE(kIntraprocessOff);
  DdsParticipant source(zero_copy_settings(), "replay");
  DdsParticipant worker(zero_copy_settings(), "focus_measure_3");
  Writer<msg::FocalFrameLocal> writer(source, 3);
  std::atomic<std::uint64_t> echoed{0};
  auto echoes = source.make_reader<msg::LocalFrameReady>([&](const msg::LocalFrameReady& r) { echoed = r.probe(); });
  LocalFrameReceiver receiver(worker, 3, [] {});
  Taker taker(receiver, 0ms);
  const auto write = [&](std::uint64_t probe, std::uint64_t serial, std::uint32_t plane) {
    ASSERT_TRUE(writer.publish_loaned([&](msg::FocalFrameLocal& s) {
      store_unaligned(s.probe(), probe);
      store_unaligned(s.serial(), serial);
      s.plane_index(plane);
      s.pixel_bytes(0);
    }));
  };
  const auto handshake = [&](std::uint64_t probe) {
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (echoed != probe && std::chrono::steady_clock::now() < until) {
      write(probe, 0, 0);
      std::this_thread::sleep_for(50ms);
    }
    return echoed == probe;
  };
  ASSERT_TRUE(handshake(41)) << "the receiver never echoed a probe";
  for (const std::uint64_t serial : {1, 2, 5, 6}) write(0, serial, static_cast<std::uint32_t>(serial));
  ASSERT_TRUE(taker.wait_for(4, 20s));
  EXPECT_EQ(taker.planes(), (std::vector<std::uint32_t>{1, 2, 5, 6}));
  EXPECT_EQ(receiver.lost(), 2u);  // serials 3 and 4
  ASSERT_TRUE(handshake(42));
  write(0, 1, 11);
  ASSERT_TRUE(taker.wait_for(5, 20s));
  EXPECT_EQ(receiver.lost(), 2u);
  EXPECT_EQ(receiver.frames(), 5u);
}

}  // namespace
}  // namespace focusdepth
