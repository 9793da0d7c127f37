#pragma once
// A map's rows on a fixed, small number of threads: the model fit's finish runs in depth_fit beside the focus
// workers, so how many cores it takes is the deployment's choice (FocusCurveFitOptions::threads), not OpenCV's
// process-wide pool size. Rows are handed out in small blocks as threads become free, since the cells that need a
// fit are unevenly spread over the image (sky and tarmac need none).
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace focusdepth {

// Calls body(first_row, end_row) over [0, rows) on `threads` threads (the caller's included; 1 = on the caller
// only). The first exception is rethrown after all threads have stopped; no block starts after it.
template <class Body>
void parallel_rows(int rows, int threads, Body body) {
  constexpr int kBlockRows = 4;
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int first; (first = next.fetch_add(kBlockRows)) < rows;) {
      try {
        body(first, std::min(first + kBlockRows, rows));
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = rows;
      }
    }
  };
  const int blocks = (rows + kBlockRows - 1) / kBlockRows;
  std::vector<std::thread> team;
  for (int t = 1; t < std::min(threads, blocks); ++t) team.emplace_back(worker);
  worker();
  for (auto& t : team) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace focusdepth
