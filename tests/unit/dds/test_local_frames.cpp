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

}  // namespace
}  // namespace focusdepth
