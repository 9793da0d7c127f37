#pragma once
// The focus workers a frame source (acquisition, `focusdepth replay`) can send frames to, as known from their
// WorkerStatus reports. A frame goes to the worker with the least work: its reported backlog plus the frames sent to
// it since that report (which the report could not count yet); equal loads take turns (round robin). A worker silent
// for too long is dropped.
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace focusdepth {

struct WorkerReport {
  std::uint32_t worker_id = 0;
  std::uint32_t backlog = 0;
  std::uint64_t processed = 0;
  std::uint64_t errors = 0;
};

class WorkerPool {
 public:
  using Clock = std::chrono::steady_clock;

  // Adds a new worker or refreshes a known one. True when the worker is new to the pool.
  bool report(const WorkerReport& r, Clock::time_point now);
  // Drops and returns every worker whose last report is older than `silence` (ascending ids).
  std::vector<std::uint32_t> expire(Clock::time_point now, Clock::duration silence);
  bool remove(std::uint32_t worker_id);

  // The worker to send the next frame to (nullopt when the pool is empty). Call note_sent once it is sent.
  std::optional<std::uint32_t> choose() const;
  void note_sent(std::uint32_t worker_id);

  bool has(std::uint32_t worker_id) const { return workers_.count(worker_id) != 0; }
  std::size_t size() const { return workers_.size(); }
  std::vector<std::uint32_t> ids() const;
  // When the longest-silent worker last reported (nullopt when empty): the next expiry is due from then.
  std::optional<Clock::time_point> oldest_report() const;
  // Reported backlog plus frames sent since the report; nullopt for an unknown worker.
  std::optional<std::uint64_t> load(std::uint32_t worker_id) const;

 private:
  struct Worker {
    WorkerReport last;
    Clock::time_point heard;
    std::uint64_t sent_since_report = 0;
    std::uint64_t last_chosen = 0;  // turn counter when last sent to; 0 = never
  };
  std::map<std::uint32_t, Worker> workers_;
  std::uint64_t turn_ = 0;
};

}  // namespace focusdepth
