#pragma once
// A map's rows on the caller and up to a few persistent helper threads, for work that a sweep's latency waits on
// (HeisenbergAccumulator's finish and last fold). Unlike parallel_rows (a fresh team per call, joined at the end),
// the caller never waits for a helper that has not started: on a loaded machine a helper thread may be scheduled
// only milliseconds later, and joining it cost more than the rows it would have done. Here the caller takes rows
// until none are left and then waits only for the blocks a helper has already begun; a helper that wakes late
// finds nothing to do. The helpers are started once per process and sleep between calls.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace focusdepth {

class RowTeam {
 public:
  static constexpr int kBlockRows = 4;  // rows handed out at a time
  static constexpr int kMaxHelpers = 7;

  // The process's team.
  static RowTeam& shared() {
    static RowTeam team;
    return team;
  }

  // Calls body(first_row, end_row) over [0, rows) on `threads` threads at most, the caller's included (1 = on the
  // caller only; also when another caller is using the team). The first exception is rethrown once no block runs;
  // no block starts after it.
  template <class Body>
  void run(int rows, int threads, const Body& body) {
    std::unique_lock use(use_mutex_, std::try_to_lock);
    const int helpers = std::min({threads - 1, kMaxHelpers, (rows - 1) / kBlockRows});
    if (!use.owns_lock() || helpers < 1) {
      for (int first = 0; first < rows; first += kBlockRows) body(first, std::min(first + kBlockRows, rows));
      return;
    }
    const auto call = [](const void* b, int first, int end) { (*static_cast<const Body*>(b))(first, end); };
    {
      std::lock_guard lock(mutex_);
      while (static_cast<int>(threads_.size()) < helpers) threads_.emplace_back([this] { help(); });
      job_ = Job{&body, call, rows, 0, 0, helpers, nullptr};  // the caller waits for no helper to wake
    }
    wake_.notify_all();
    work();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return job_.running == 0; });
    const std::exception_ptr failure = job_.failure;
    job_ = Job{};
    lock.unlock();
    if (failure) std::rethrow_exception(failure);
  }

  // a() and b(), side by side when threads > 1 and a helper is free in time, else one after the other.
  template <class A, class B>
  void run_both(int threads, const A& a, const B& b) {
    run(2 * kBlockRows, threads, [&](int first, int) { first == 0 ? a() : b(); });
  }

  ~RowTeam() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  struct Job {
    const void* body = nullptr;
    void (*call)(const void*, int, int) = nullptr;
    int rows = 0, next = 0;
    int running = 0;  // blocks begun and not finished
    int helpers = 0;  // helpers invited (the others stay asleep)
    std::exception_ptr failure;
  };

  RowTeam() = default;

  // Blocks of the current job until none is left (mutex_ not held).
  void work() {
    std::unique_lock lock(mutex_);
    while (job_.body && job_.next < job_.rows && !job_.failure) {
      const int first = job_.next, end = std::min(first + kBlockRows, job_.rows);
      job_.next = end;
      ++job_.running;
      const void* body = job_.body;
      const auto call = job_.call;
      lock.unlock();
      try {
        call(body, first, end);
      } catch (...) {
        lock.lock();
        if (!job_.failure) job_.failure = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      if (--job_.running == 0) done_.notify_all();
    }
  }

  void help() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stopping_ || (job_.body && job_.next < job_.rows && job_.helpers > 0); });
      if (stopping_) return;
      --job_.helpers;
      lock.unlock();
      work();
      lock.lock();
    }
  }

  std::mutex use_mutex_;  // one job at a time
  std::mutex mutex_;      // guards everything below
  std::condition_variable wake_, done_;
  Job job_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace focusdepth
