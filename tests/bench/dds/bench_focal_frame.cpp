// FocalFrame publish -> callback over the shared-memory profile (deploy/dds/local.xml: SHM only, no sockets), one
// frame in flight at a time: the per-frame cost a sweep pays between acquisition and a focus worker. Two
// participants in one process with intraprocess delivery off, so the bytes take the inter-process path.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "dds/participant.hpp"

namespace focusdepth {
namespace {

using namespace std::chrono_literals;

void BM_FocalFrameShm(benchmark::State& state) {
  static const bool intraprocess_off = [] {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    return true;
  }();
  (void)intraprocess_off;
  DdsSettings settings;
  settings.profile_file = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/dds/local.xml";
  settings.domain_id = 100 + static_cast<int>(getpid() % 120);

  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  DdsParticipant worker_side(settings, "bench_worker");
  DdsParticipant acquisition_side(settings, "bench_acquisition");
  std::atomic<std::uint32_t> last{0};
  auto reader = worker_side.make_reader<msg::FocalFrame>(
      [&](const msg::FocalFrame& f) { last.store(f.plane_index(), std::memory_order_release); },
      ReaderOptions{.worker_id = 1});
  auto writer = acquisition_side.make_writer<msg::FocalFrame>();
  if (!writer->wait_for_matched(1, 10s) || !reader->wait_for_matched(1, 10s)) {
    state.SkipWithError("no match");
    return;
  }
  msg::FocalFrame frame;
  frame.worker_id(1);
  frame.width(static_cast<std::uint32_t>(width));
  frame.height(static_cast<std::uint32_t>(height));
  frame.encoding(static_cast<std::uint8_t>(msg::MONO8));
  frame.pixels(std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 0x80));
  std::uint32_t n = 0;
  for (auto _ : state) {
    frame.plane_index(++n);
    writer->publish(frame);
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (last.load(std::memory_order_acquire) != n) {
      if (std::chrono::steady_clock::now() > deadline) {
        state.SkipWithError("frame lost");
        return;
      }
      std::this_thread::yield();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(width) * height);
}
BENCHMARK(BM_FocalFrameShm)->Args({320, 240})->Args({640, 480})->Args({1280, 1024})->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace focusdepth
