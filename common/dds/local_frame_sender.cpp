#include "dds/local_frame_sender.hpp"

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

// The frame's fields and pixels into the pool's sample (the one copy of the pixels on this path).
void fill(msg::FocalFrameLocal& out, const msg::FocalFrame& f) {
  store_unaligned(out.stamp_ns(), f.stamp_ns());
  store_unaligned(out.frame_id(), f.frame_id());
  store_unaligned(out.probe(), std::uint64_t{0});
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

void LocalFrameSender::refresh(Channel& c) {
  const int ever = c.writer->matches_ever(), now = c.writer->matched();
  if (c.probe != 0 && ever == c.matches_seen && now == c.matched_seen) return;
  c.probe = next_probe_++;
  c.matches_seen = ever;
  c.matched_seen = now;
  c.echoed = false;
  c.probed_at = {};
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
  }
}

void LocalFrameSender::on_echo(const msg::LocalFrameReady& r) {
  std::lock_guard lock(mutex_);
  auto it = channels_.find(r.worker_id());
  if (it != channels_.end() && it->second.probe == r.probe()) it->second.echoed = true;
}

void LocalFrameSender::prepare(std::uint32_t worker_id) {
  std::lock_guard lock(mutex_);
  Channel& c = channel(worker_id);
  refresh(c);
  probe_if_due(c);
}

bool LocalFrameSender::ready(std::uint32_t worker_id) {
  std::lock_guard lock(mutex_);
  Channel& c = channel(worker_id);
  refresh(c);
  return c.echoed;
}

bool LocalFrameSender::publish(const msg::FocalFrame& frame) {
  std::lock_guard lock(mutex_);
  Channel& c = channel(frame.worker_id());
  refresh(c);
  if (!c.echoed) {
    probe_if_due(c);
    return false;
  }
  if (frame.pixels().size() > kLocalPixelBytes) {
    return false;  // over FocalFrame's bound too: the sequence topic's writer refuses it and says so
  }
  if (!c.writer->publish_loaned([&frame](msg::FocalFrameLocal& s) { fill(s, frame); })) {
    ++failures_;
    last_error_ = c.writer->last_error();
    c.probe = 0;  // start over: a new nonce, and the sequence topic meanwhile
    refresh(c);
    return false;
  }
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

std::string LocalFrameSender::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

}  // namespace focusdepth
