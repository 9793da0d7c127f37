#include "program/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace focusdepth {
namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string rate_text(double per_second) {
  char b[32];
  std::snprintf(b, sizeof b, per_second >= 10 ? "%.0f/s" : "%.2g/s", per_second);
  return b;
}

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "-";
  const long s = std::lround(seconds);
  char b[32];
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

std::string format_progress(const std::string& label, std::size_t done, std::size_t total, double elapsed_s) {
  const bool timed = done > 0 && elapsed_s > 0;
  const double rate = timed ? static_cast<double>(done) / elapsed_s : 0;
  std::string line = label;
  line.append("  ").append(std::to_string(done));
  if (total > 0) {
    char pct[16];
    std::snprintf(pct, sizeof pct, "  %3.0f %%", 100.0 * static_cast<double>(std::min(done, total)) / total);
    line.append("/").append(std::to_string(total)).append(pct);
  }
  line.append("  ").append(timed ? rate_text(rate) : "-/s");
  if (total > 0) {
    const double left = done >= total ? 0.0 : static_cast<double>(total - done) / rate;
    line.append("  ETA ").append(timed || done >= total ? format_duration(left) : "-");
  } else {
    line.append("  ").append(format_duration(elapsed_s));  // no end to count down to: the time so far
  }
  return line;
}

bool progress_wanted(std::FILE* stream) {
  if (const char* forced = std::getenv("FOCUSDEPTH_PROGRESS"); forced && *forced) return std::strcmp(forced, "0") != 0;
  return isatty(fileno(stream)) == 1;
}

ProgressDisplay::ProgressDisplay(std::string label, std::size_t total)
    : ProgressDisplay(std::move(label), total, Settings{}) {}

ProgressDisplay::ProgressDisplay(std::string label, std::size_t total, Settings settings)
    : label_(std::move(label)), total_(total), settings_(std::move(settings)) {
  start_s_ = last_draw_s_ = now();
  if (settings_.enabled) {
    std::lock_guard lock(mutex_);
    draw(start_s_);
  }
}

ProgressDisplay::~ProgressDisplay() { finish(); }

double ProgressDisplay::now() const { return settings_.clock ? settings_.clock() : steady_seconds(); }

void ProgressDisplay::advance(std::size_t units) {
  std::lock_guard lock(mutex_);
  done_ += units;
  if (!settings_.enabled || finished_) return;
  const double t = now();
  if (redraw_now_ || t - last_draw_s_ >= settings_.redraw_interval_s || (total_ > 0 && done_ >= total_ && units > 0))
    draw(t);
}

void ProgressDisplay::clear() {
  std::lock_guard lock(mutex_);
  if (!settings_.enabled || finished_) return;
  std::fprintf(settings_.out, "\r%*s\r", static_cast<int>(last_width_), "");
  std::fflush(settings_.out);
  last_width_ = 0;
  redraw_now_ = true;
}

void ProgressDisplay::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!settings_.enabled) return;
  draw(now());
  std::fputc('\n', settings_.out);
  std::fflush(settings_.out);
}

std::size_t ProgressDisplay::done() const {
  std::lock_guard lock(mutex_);
  return done_;
}

void ProgressDisplay::draw(double t) {
  const std::string line = format_progress(label_, done_, total_, t - start_s_);
  // \r returns to the line's start; spaces blank what a longer earlier line left (no terminal escape needed).
  const std::size_t pad = last_width_ > line.size() ? last_width_ - line.size() : 0;
  std::fprintf(settings_.out, "\r%s%*s", line.c_str(), static_cast<int>(pad), "");
  std::fflush(settings_.out);
  last_width_ = line.size();
  last_draw_s_ = t;
  redraw_now_ = false;
}

}  // namespace focusdepth
