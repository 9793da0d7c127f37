#pragma once
// Independent jobs on a few threads: `eval` runs one sweep per job (each with its own renderer, focus measure and
// accumulator), which scales better than parallelising inside one small frame.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace focusdepth {

// Runs fn(i) for every i in [0, n) on `threads` threads (the caller's included); after a failure no new job starts,
// and the first exception is rethrown once all threads have stopped.
template <class Fn>
void parallel_indices(std::size_t n, unsigned threads, Fn fn) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1u, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace focusdepth
