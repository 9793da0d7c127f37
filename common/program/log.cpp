#include "program/log.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <vector>

namespace focusdepth {
namespace {

std::atomic<int> g_threshold{static_cast<int>(LogLevel::info)};

const char* level_word(LogLevel level) {
  switch (level) {
    case LogLevel::error: return "ERROR";
    case LogLevel::warn: return "WARN";
    case LogLevel::info: return "INFO";
    case LogLevel::debug: return "DEBUG";
  }
  return "?";
}

// "2026-12-18T05:45:50.123Z ": the time a reader of a plain log file needs, in UTC so hosts compare.
std::string timestamp(std::chrono::system_clock::time_point now) {
  const auto since = now.time_since_epoch();
  const std::time_t seconds = std::chrono::duration_cast<std::chrono::seconds>(since).count();
  const long ms = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(since).count() % 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03ldZ ", ms);
  return text;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // nowhere left to complain to
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::optional<LogLevel> parse_log_level(std::string_view name) {
  if (name == "error") return LogLevel::error;
  if (name == "warn") return LogLevel::warn;
  if (name == "info") return LogLevel::info;
  if (name == "debug") return LogLevel::debug;
  return std::nullopt;
}

const char* log_level_choices() { return "error|warn|info|debug"; }

void set_log_level(LogLevel threshold) { g_threshold = static_cast<int>(threshold); }

LogLevel log_level() { return static_cast<LogLevel>(g_threshold.load()); }

bool is_journal_stream(const char* journal_stream, int fd) {
  if (journal_stream == nullptr) return false;
  unsigned long long device = 0, inode = 0;
  char rest = 0;
  if (std::sscanf(journal_stream, "%llu:%llu%c", &device, &inode, &rest) != 2) return false;
  struct stat st {};
  if (::fstat(fd, &st) != 0) return false;
  return static_cast<unsigned long long>(st.st_dev) == device && static_cast<unsigned long long>(st.st_ino) == inode;
}

std::string format_log_lines(LogLevel level, std::string_view message, bool journal,
                             std::chrono::system_clock::time_point now) {
  while (!message.empty() && message.back() == '\n') message.remove_suffix(1);
  std::string prefix;
  if (journal) {
    prefix.append(1, '<').append(std::to_string(static_cast<int>(level))).append(1, '>');
  } else {
    prefix.append(timestamp(now)).append(level_word(level)).append(1, ' ');
  }
  std::string out;
  std::size_t start = 0;
  do {  // every line its own prefix: the journal files each line as a record of its own
    const std::size_t end = std::min(message.find('\n', start), message.size());
    out.append(prefix).append(message.substr(start, end - start)).push_back('\n');
    start = end + 1;
  } while (start <= message.size());
  return out;
}

void log_message(LogLevel level, std::string_view message) {
  if (!log_enabled(level)) return;
  // Asked at every line (one fstat): stderr may be redirected after start, and a child inherits JOURNAL_STREAM
  // with a stderr of its own.
  const bool journal = is_journal_stream(std::getenv("JOURNAL_STREAM"), STDERR_FILENO);
  static std::mutex mutex;
  const std::string text = format_log_lines(level, message, journal, std::chrono::system_clock::now());
  std::lock_guard lock(mutex);
  write_all(STDERR_FILENO, text);
}

void log_printf(LogLevel level, const char* format, ...) {
  if (!log_enabled(level)) return;
  std::va_list args;
  va_start(args, format);
  std::va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::vector<char> text(static_cast<std::size_t>(n > 0 ? n : 0) + 1);
  std::vsnprintf(text.data(), text.size(), format, again);
  va_end(again);
  log_message(level, std::string_view(text.data(), text.size() - 1));
}

}  // namespace focusdepth
