#pragma once
// Progress of a long command (`focusdepth eval`, `render`, `calibrate`, `record`) on a terminal: one line on stderr,
// "label  12/70  17 %  3.2/s  ETA 0:15", redrawn in place with \r, and a newline when the work is done.
//
// Only for a person watching: when stderr is not a terminal (a test, a log, systemd's journal) nothing is written at
// all, so progress never mixes into what a program's output is checked or parsed for. FOCUSDEPTH_PROGRESS=1 forces
// it on (a test through a pipe), FOCUSDEPTH_PROGRESS=0 off (a terminal recording). Redraws are limited to a few per
// second: a sweep of 1000 frames must not cost 1000 writes to a slow terminal.
//
// Thread-safe: eval's parallel sweeps call advance() from several threads.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

namespace focusdepth {

// "label  12/70  17 %  3.2/s  ETA 0:15" after `elapsed_s` seconds; before the first unit is done (or with no time
// elapsed) the rate and ETA are "-". total 0, work of unknown size: the count, rate and time so far
// ("label  12  3.2/s  0:04").
std::string format_progress(const std::string& label, std::size_t done, std::size_t total, double elapsed_s);
// "0:15", "12:05", "1:02:03"
std::string format_duration(double seconds);

// Whether progress is shown on `stream`: FOCUSDEPTH_PROGRESS=1/0 if set, else whether the stream is a terminal.
bool progress_wanted(std::FILE* stream);

class ProgressDisplay {
 public:
  // Seconds since any fixed origin; steady_clock unless a test injects its own.
  using Clock = std::function<double()>;
  struct Settings {
    std::FILE* out = stderr;
    bool enabled = progress_wanted(stderr);  // the "is a terminal" answer (tests set it)
    Clock clock;                             // empty: std::chrono::steady_clock
    double redraw_interval_s = 0.2;
  };

  ProgressDisplay(std::string label, std::size_t total);
  ProgressDisplay(std::string label, std::size_t total, Settings settings);
  ~ProgressDisplay();  // finish()
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  // `units` more done; redraws when the last redraw is redraw_interval_s old or the work is complete (0 units: a
  // redraw of the rate and ETA, for a caller that polls).
  void advance(std::size_t units = 1);
  // Blanks the line (before other output to the same terminal); the next advance(), even of 0 units, redraws it.
  void clear();
  // The final line (done/total, the average rate, the time taken) and a newline; later calls do nothing.
  void finish();

  std::size_t done() const;
  bool enabled() const { return settings_.enabled; }

 private:
  double now() const;
  void draw(double t);  // with mutex_ held

  std::string label_;
  std::size_t total_;
  Settings settings_;
  mutable std::mutex mutex_;
  std::size_t done_ = 0;
  double start_s_ = 0, last_draw_s_ = 0;
  std::size_t last_width_ = 0;  // of the line drawn, so that a shorter one blanks its tail
  bool finished_ = false, redraw_now_ = false;
};

}  // namespace focusdepth
