#pragma once
// What a program says on stderr, by level: error, warn, info (the default threshold), debug (--log-level, answered
// by program/standard_options). Each line is "2026-12-18T05:45:50.123Z INFO acquisition: running, ..." (UTC, ms),
// except when stderr is systemd's journal stream (JOURNAL_STREAM names it, systemd.exec(5)): then "<6>acquisition:
// running, ...", the syslog priority the journal files the line under, with no time (the journal has its own).
// A line is written whole with one write(2), so lines of threads and processes sharing stderr never interleave.
// Messages keep their "NAME: " start; a program's normal output goes to stdout as before.
#include <chrono>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

namespace focusdepth {

// The values are the syslog priorities of sd-daemon(3)'s "<N>" prefixes.
enum class LogLevel : int { error = 3, warn = 4, info = 6, debug = 7 };

// "error", "warn", "info", "debug" (as --log-level takes them); nullopt for anything else.
std::optional<LogLevel> parse_log_level(std::string_view name);
// The names --log-level takes, "error|warn|info|debug", for usage and messages.
const char* log_level_choices();

void set_log_level(LogLevel threshold);  // lines above it (less severe) are dropped
LogLevel log_level();
inline bool log_enabled(LogLevel level) { return static_cast<int>(level) <= static_cast<int>(log_level()); }

// True when JOURNAL_STREAM's "DEVICE:INODE" (as systemd sets it) is the file open on `fd`.
bool is_journal_stream(const char* journal_stream, int fd);

// The text written for `message` (each of its lines prefixed, each ending in '\n').
std::string format_log_lines(LogLevel level, std::string_view message, bool journal,
                             std::chrono::system_clock::time_point now);

// Writes `message` to stderr at `level` when the threshold lets it through.
void log_message(LogLevel level, std::string_view message);

// The message is its parts streamed one after another (as into std::cerr): log_info("acquisition: ", n, " planes").
template <class... Parts>
void log_at(LogLevel level, const Parts&... parts) {
  if (!log_enabled(level)) return;
  std::ostringstream text;
  (text << ... << parts);
  log_message(level, text.str());
}
template <class... Parts>
void log_error(const Parts&... parts) {
  log_at(LogLevel::error, parts...);
}
template <class... Parts>
void log_warn(const Parts&... parts) {
  log_at(LogLevel::warn, parts...);
}
template <class... Parts>
void log_info(const Parts&... parts) {
  log_at(LogLevel::info, parts...);
}
template <class... Parts>
void log_debug(const Parts&... parts) {
  log_at(LogLevel::debug, parts...);
}

// printf-style, for messages with fixed precisions ("%.2f m/s").
void log_printf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

}  // namespace focusdepth
