#pragma once
// The frame source's half of zero-copy FocalFrame (dds: zero_copy): one data-sharing writer per worker on
// focusdepth/local/FocalFrame/<id>, whose samples the source fills in place in the shared pool. A data-sharing
// reader that matches after its writer starts at the pool's end and silently misses what came before, and
// discovery is asymmetric, so a match seen here proves nothing about the far side. So a worker is addressed over
// its local topic only once it has shown it sees this writer: the sender writes a probe (a nonce, no pixels)
// until the worker echoes that nonce on LocalFrameReady. A new reader on the topic (the worker restarted) or a
// lost one gets a new nonce, so the echo of an earlier reader never counts. Until then, and for a worker that
// never echoes (another host, another vendor, zero_copy off there), the caller sends the sequence topic.
// The local writer is keep-last (topic::local::kFocalFrame.history_depth): a sample written beyond the history
// reuses the slot of one the worker may not have taken yet, which the worker then never sees. So at most that many
// samples are left unacknowledged per worker (a data-sharing reader acknowledges a sample once it took it); with
// the history full, a frame waits a while for the worker to take them, then goes on the sequence topic instead
// (counted in overflows()). Each frame carries its serial since the probe, so a worker counts any frame lost on
// this path anyway.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <focusdepth.h>
#include <focusdepth_local.h>

#include "dds/participant.hpp"

namespace focusdepth {

class LocalFrameSender {
 public:
  explicit LocalFrameSender(DdsParticipant& participant);
  ~LocalFrameSender();
  LocalFrameSender(const LocalFrameSender&) = delete;
  LocalFrameSender& operator=(const LocalFrameSender&) = delete;

  // `frame` to its worker_id over the local topic, copied once into the loaned sample: true when sent so.
  // False when that worker is not shown ready, or its local history stayed full of frames it had not taken (then
  // send it on the sequence topic); a probe goes out if due.
  // A loan or write that fails is counted, and said in last_error(), and the worker is probed anew.
  bool publish(const msg::FocalFrame& frame);
  // Opens the worker's local writer and probes it if due, without a frame (call it as workers report in).
  void prepare(std::uint32_t worker_id);
  // Probes each of workers 0..count-1 until all echoed or the timeout passed; true if all did.
  bool wait_ready(std::uint32_t count, std::chrono::milliseconds timeout);
  bool ready(std::uint32_t worker_id);
  // Blocks until every worker acknowledged what was written to it, or the timeout passed (before shutting down).
  void wait_for_acknowledgments(std::chrono::milliseconds timeout);

  std::uint64_t frames_sent() const;  // over the local topics
  std::uint64_t failures() const;     // loans or writes refused
  std::uint64_t overflows() const;    // frames left to the sequence topic: that worker's local history was full
  std::string last_error() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Channel {
    std::unique_ptr<Writer<msg::FocalFrameLocal>> writer;
    std::uint64_t probe = 0;  // the nonce the worker must echo
    int matches_seen = 0;     // writer's matches_ever when `probe` was chosen
    int matched_seen = 0;     // writer's matched then
    bool echoed = false;
    std::uint64_t serial = 0;  // frames written since `probe` was chosen
    int unacknowledged = 0;    // samples written (probes too) since every reader last acknowledged all
    Clock::time_point probed_at{};
  };

  Channel& channel(std::uint32_t worker_id);  // with mutex_ held
  // A new nonce when the writer's readers changed, and `echoed` from echoes_; with mutex_ held.
  void refresh(std::uint32_t worker_id, Channel& c);
  void probe_if_due(Channel& c);                                          // with mutex_ held
  bool history_has_room(Channel& c, std::unique_lock<std::mutex>& lock);  // may wait, unlocking meanwhile
  void on_echo(const msg::LocalFrameReady& r);

  DdsParticipant& participant_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, Channel> channels_;
  std::uint64_t next_probe_;
  std::uint64_t frames_sent_ = 0, failures_ = 0, overflows_ = 0;
  std::string last_error_;
  // The newest echo per worker, apart from mutex_: the echo's listener runs with Fast DDS' receive lock held, and
  // mutex_ is held while a writer is made, which needs that lock (they deadlocked: acquisition made no frame reach
  // any worker). The listener takes only echo_mutex_, and nothing calls into DDS with it held.
  std::mutex echo_mutex_;
  std::map<std::uint32_t, std::uint64_t> echoes_;
  std::unique_ptr<Reader<msg::LocalFrameReady>> echo_reader_;  // last: no callback before the rest exists
};

}  // namespace focusdepth
