#include "dds/local_frame_sender.hpp"

#include "dds/topics.hpp"
#include "dds/unaligned_field.hpp"

#include <cstring>
#include <random>
#include <tuple>
#include <type_traits>
#include <utility>
#include <thread>

namespace focusdepth {
namespace {

constexpr std::size_t kLocalPixelBytes =
    std::tuple_size_v<std::remove_reference_t<decltype(std::declval<msg::FocalFrameLocal&>().pixels())>>;

// A worker that has not echoed yet is probed this often: a few probes per discovery round trip.
constexpr auto kProbePeriod = std::chrono::milliseconds(50);
// How long a frame waits for room in its worker's full local history before it takes the sequence topic: a
// history's worth of frames at a worker's pace (tens of ms each), well within a worker's timeout (1 s).
constexpr auto kHistoryWait = std::chrono::milliseconds(500);

// The frame's fields and pixels into the pool's sample (the one copy of the pixels on this path).
void fill(msg::FocalFrameLocal& out, const msg::FocalFrame& f, std::uint64_t serial) {
  store_unaligned(out.stamp_ns(), f.stamp_ns());
  store_unaligned(out.frame_id(), f.frame_id());
  store_unaligned(out.probe(), std::uint64_t{0});
  store_unaligned(out.serial(), serial);
  store_unaligned(out.focus_distance_m(), f.focus_distance_m());
  store_unaligned(out.power_dpt(), f.power_dpt());
  store_unaligned(out.exposure_us(), f.exposure_us());
  out.worker_id(f.worker_id());
  out.sweep_id(f.sweep_id());
  out.plane_index(f.plane_index());
  out.width(f.width());
  out.height(f.height());
  out.encoding(f.encoding());
  out.pixel_bytes(static_cast<std::uint32_t>(f.pixels().size()));  // fits: publish checked it
  std::memcpy(out.pixels().data(), f.pixels().data(), f.pixels().size());
}

}  // namespace

LocalFrameSender::LocalFrameSender(DdsParticipant& participant)
    : participant_(participant), next_probe_((std::uint64_t{std::random_device{}()} << 32) | 1) {
  echo_reader_ = participant_.make_reader<msg::LocalFrameReady>([this](const msg::LocalFrameReady& r) { on_echo(r); });
}

LocalFrameSender::~LocalFrameSender() { echo_reader_.reset(); }

LocalFrameSender::Channel& LocalFrameSender::channel(std::uint32_t worker_id) {
  auto it = channels_.find(worker_id);
  if (it != channels_.end()) return it->second;
  Channel& c = channels_[worker_id];
  c.writer = participant_.make_writer<msg::FocalFrameLocal>(worker_id);
  return c;
}

void LocalFrameSender::refresh(std::uint32_t worker_id, Channel& c) {
  const int ever = c.writer->matches_ever(), now = c.writer->matched();
  if (c.probe == 0 || ever != c.matches_seen || now != c.matched_seen) {
    c.probe = next_probe_++;
    c.matches_seen = ever;
    c.matched_seen = now;
    c.echoed = false;
    c.serial = 0;
    c.probed_at = {};
  }
  if (c.echoed) return;
  std::lock_guard lock(echo_mutex_);
  const auto it = echoes_.find(worker_id);
  c.echoed = it != echoes_.end() && it->second == c.probe;
}

void LocalFrameSender::probe_if_due(Channel& c) {
  if (c.echoed || c.writer->matched() == 0 || Clock::now() - c.probed_at < kProbePeriod) return;
  c.probed_at = Clock::now();
  const std::uint64_t probe = c.probe;
  const bool ok = c.writer->publish_loaned([probe](msg::FocalFrameLocal& s) {
    store_unaligned(s.probe(), probe);
    s.pixel_bytes(0);
    s.width(0);
    s.height(0);
  });
  if (!ok) {
    ++failures_;
    last_error_ = c.writer->last_error();
    return;
  }
  ++c.unacknowledged;
}

bool LocalFrameSender::history_has_room(Channel& c, std::unique_lock<std::mutex>& lock) {
  constexpr int kDepth = topic::local::kFocalFrame.history_depth;
  // Acknowledgments come one by one but are seen only all at once: looking early keeps the count low.
  if (c.unacknowledged >= kDepth / 2 && c.writer->wait_for_acknowledgments(std::chrono::milliseconds(0))) {
    c.unacknowledged = 0;
  }
  if (c.unacknowledged < kDepth) return true;
  // Full: wait for the worker to take what it holds (the source waits, as for a full window), but not for a
  // stalled one. Not holding mutex_ (prepare() from another thread may go on); the channel stays (never erased).
  Writer<msg::FocalFrameLocal>& writer = *c.writer;
  lock.unlock();
  const bool acknowledged = writer.wait_for_acknowledgments(kHistoryWait);
  lock.lock();
  if (acknowledged) c.unacknowledged = 0;
  return acknowledged;
}

void LocalFrameSender::on_echo(const msg::LocalFrameReady& r) {
  std::lock_guard lock(echo_mutex_);
  echoes_[r.worker_id()] = r.probe();
}

void LocalFrameSender::prepare(std::uint32_t worker_id) {
  std::lock_guard lock(mutex_);
  Channel& c = channel(worker_id);
  refresh(worker_id, c);
  probe_if_due(c);
}

bool LocalFrameSender::ready(std::uint32_t worker_id) {
  std::lock_guard lock(mutex_);
  Channel& c = channel(worker_id);
  refresh(worker_id, c);
  return c.echoed;
}

bool LocalFrameSender::publish(const msg::FocalFrame& frame) {
  std::unique_lock lock(mutex_);
  Channel& c = channel(frame.worker_id());
  refresh(frame.worker_id(), c);
  if (!c.echoed) {
    probe_if_due(c);
    return false;
  }
  if (frame.pixels().size() > kLocalPixelBytes) {
    return false;  // over FocalFrame's bound too: the sequence topic's writer refuses it and says so
  }
  if (!history_has_room(c, lock)) {
    ++overflows_;
    return false;
  }
  const std::uint64_t serial = c.serial + 1;
  if (!c.writer->publish_loaned([&frame, serial](msg::FocalFrameLocal& s) { fill(s, frame, serial); })) {
    ++failures_;
    last_error_ = c.writer->last_error();
    c.probe = 0;  // start over: a new nonce, and the sequence topic meanwhile
    refresh(frame.worker_id(), c);
    return false;
  }
  c.serial = serial;
  ++c.unacknowledged;
  ++frames_sent_;
  return true;
}

bool LocalFrameSender::wait_ready(std::uint32_t count, std::chrono::milliseconds timeout) {
  const Clock::time_point until = Clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (std::uint32_t k = 0; k < count; ++k) {
      prepare(k);
      all = ready(k) && all;
    }
    if (all) return true;
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void LocalFrameSender::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  std::lock_guard lock(mutex_);
  for (auto& [id, c] : channels_) c.writer->wait_for_acknowledgments(timeout);
}

std::uint64_t LocalFrameSender::frames_sent() const {
  std::lock_guard lock(mutex_);
  return frames_sent_;
}

std::uint64_t LocalFrameSender::failures() const {
  std::lock_guard lock(mutex_);
  return failures_;
}

std::uint64_t LocalFrameSender::overflows() const {
  std::lock_guard lock(mutex_);
  return overflows_;
}

std::string LocalFrameSender::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

}  // namespace focusdepth
