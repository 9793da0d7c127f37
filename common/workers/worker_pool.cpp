#include "workers/worker_pool.hpp"

namespace focusdepth {

bool WorkerPool::report(const WorkerReport& r, Clock::time_point now) {
  auto [it, added] = workers_.try_emplace(r.worker_id);
  it->second.last = r;
  it->second.heard = now;
  it->second.sent_since_report = 0;
  return added;
}

std::vector<std::uint32_t> WorkerPool::expire(Clock::time_point now, Clock::duration silence) {
  std::vector<std::uint32_t> gone;
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (now - it->second.heard > silence) {
      gone.push_back(it->first);
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
  return gone;
}

bool WorkerPool::remove(std::uint32_t worker_id) { return workers_.erase(worker_id) != 0; }

std::optional<std::uint32_t> WorkerPool::choose() const {
  std::optional<std::uint32_t> best;
  std::uint64_t best_load = 0, best_turn = 0;
  for (const auto& [id, w] : workers_) {
    const std::uint64_t load = w.last.backlog + w.sent_since_report;
    if (!best || load < best_load || (load == best_load && w.last_chosen < best_turn)) {
      best = id;
      best_load = load;
      best_turn = w.last_chosen;
    }
  }
  return best;
}

void WorkerPool::note_sent(std::uint32_t worker_id) {
  auto it = workers_.find(worker_id);
  if (it == workers_.end()) return;
  ++it->second.sent_since_report;
  it->second.last_chosen = ++turn_;
}

std::vector<std::uint32_t> WorkerPool::ids() const {
  std::vector<std::uint32_t> v;
  for (const auto& [id, w] : workers_) v.push_back(id);
  return v;
}

std::optional<WorkerPool::Clock::time_point> WorkerPool::oldest_report() const {
  std::optional<Clock::time_point> t;
  for (const auto& [id, w] : workers_) {
    if (!t || w.heard < *t) t = w.heard;
  }
  return t;
}

std::optional<std::uint64_t> WorkerPool::load(std::uint32_t worker_id) const {
  auto it = workers_.find(worker_id);
  if (it == workers_.end()) return std::nullopt;
  return it->second.last.backlog + it->second.sent_since_report;
}

}  // namespace focusdepth
