// The log's lines: the level threshold, the timestamped form on a plain stderr, and the journal's "<N>" form when
// JOURNAL_STREAM names the file stderr is (as systemd sets it for a service whose output goes to the journal).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "program/log.hpp"

namespace focusdepth {
namespace {

// 2026-12-18T05:45:50.123Z
const std::chrono::system_clock::time_point kNoon =
    std::chrono::system_clock::time_point(std::chrono::seconds(1797572750) + std::chrono::milliseconds(123));

// The threshold set for one test, put back after it.
struct ScopedLevel {
  explicit ScopedLevel(LogLevel level) : before(log_level()) { set_log_level(level); }
  ~ScopedLevel() { set_log_level(before); }
  LogLevel before;
};

// JOURNAL_STREAM set (or unset, for nullptr) for one test, put back after it.
struct ScopedJournalStream {
  explicit ScopedJournalStream(const std::string* value) {
    if (const char* old = std::getenv("JOURNAL_STREAM")) before = old;
    if (value)
      ::setenv("JOURNAL_STREAM", value->c_str(), 1);
    else
      ::unsetenv("JOURNAL_STREAM");
  }
  ~ScopedJournalStream() {
    if (before)
      ::setenv("JOURNAL_STREAM", before->c_str(), 1);
    else
      ::unsetenv("JOURNAL_STREAM");
  }
  std::optional<std::string> before;
};

std::string device_inode(int fd) {
  struct stat st {};
  EXPECT_EQ(::fstat(fd, &st), 0);
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

TEST(Log, PlainLinesStartWithTheUtcTimeInMillisecondsAndTheLevel) {
  EXPECT_EQ(format_log_lines(LogLevel::info, "acquisition: running", false, kNoon),
            "2026-12-18T05:45:50.123Z INFO acquisition: running\n");
  EXPECT_EQ(format_log_lines(LogLevel::error, "x", false, kNoon + std::chrono::milliseconds(877)),
            "2026-12-18T05:45:51.000Z ERROR x\n");
  EXPECT_EQ(format_log_lines(LogLevel::warn, "a\nb\n", false, kNoon),
            "2026-12-18T05:45:50.123Z WARN a\n2026-12-18T05:45:50.123Z WARN b\n");  // every line its prefix
  EXPECT_EQ(format_log_lines(LogLevel::debug, "", false, kNoon), "2026-12-18T05:45:50.123Z DEBUG \n");
}

TEST(Log, JournalLinesCarryTheSyslogPriorityAndNoTime) {
  EXPECT_EQ(format_log_lines(LogLevel::error, "depth_fit: bad", true, kNoon), "<3>depth_fit: bad\n");
  EXPECT_EQ(format_log_lines(LogLevel::warn, "w", true, kNoon), "<4>w\n");
  EXPECT_EQ(format_log_lines(LogLevel::info, "one\ntwo", true, kNoon), "<6>one\n<6>two\n");
  EXPECT_EQ(format_log_lines(LogLevel::debug, "d", true, kNoon), "<7>d\n");
}

TEST(Log, LevelsAreParsedByName) {
  EXPECT_EQ(parse_log_level("error"), LogLevel::error);
  EXPECT_EQ(parse_log_level("warn"), LogLevel::warn);
  EXPECT_EQ(parse_log_level("info"), LogLevel::info);
  EXPECT_EQ(parse_log_level("debug"), LogLevel::debug);
  for (const char* bad : {"", "INFO", "warning", "verbose", "6"}) EXPECT_FALSE(parse_log_level(bad)) << bad;
  EXPECT_STREQ(log_level_choices(), "error|warn|info|debug");
}

TEST(Log, TheThresholdDropsLessSevereLines) {
  const ScopedJournalStream plain(nullptr);
  {
    const ScopedLevel level(LogLevel::warn);
    testing::internal::CaptureStderr();
    log_error("e ", 1);
    log_warn("w ", 2.5);
    log_info("i");
    log_debug("d");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_THAT(err, testing::MatchesRegex("[-0-9T:.]+Z ERROR e 1\n[-0-9T:.]+Z WARN w 2.5\n"));
  }
  EXPECT_EQ(log_level(), LogLevel::info);  // the default
  testing::internal::CaptureStderr();
  log_info("i");
  log_debug("d");
  log_printf(LogLevel::info, "%s %.2f", "p", 1.0 / 3);
  EXPECT_THAT(testing::internal::GetCapturedStderr(), testing::MatchesRegex(".*Z INFO i\n.*Z INFO p 0.33\n"));
  const ScopedLevel debug(LogLevel::debug);
  testing::internal::CaptureStderr();
  log_debug("d");
  EXPECT_THAT(testing::internal::GetCapturedStderr(), testing::EndsWith("Z DEBUG d\n"));
}

// Under systemd, stderr is the journal's stream socket and JOURNAL_STREAM names it: the priority prefix, no time.
// A JOURNAL_STREAM inherited with stderr elsewhere (a service's child writing to a file) is not the journal.
TEST(Log, JournalPrefixWhenJournalStreamNamesStderr) {
  testing::internal::CaptureStderr();  // stderr is now a file: name it
  const std::string ours = device_inode(STDERR_FILENO);
  {
    const ScopedJournalStream journal(&ours);
    log_warn("brake_monitor: late");
    log_error("brake_monitor: gone");
  }
  const std::string other = "1:1";
  {
    const ScopedJournalStream elsewhere(&other);
    log_info("plain");
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, testing::MatchesRegex("<4>brake_monitor: late\n<3>brake_monitor: gone\n[-0-9T:.]+Z INFO plain\n"))
      << err;
}

TEST(Log, JournalStreamIsDeviceColonInode) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const int fd = ::fileno(f);
  const std::string name = device_inode(fd);
  EXPECT_TRUE(is_journal_stream(name.c_str(), fd));
  EXPECT_FALSE(is_journal_stream(nullptr, fd));
  for (const std::string& bad : {std::string(""), name + "x", name.substr(0, name.find(':')), std::string("a:b"),
                                 name.substr(0, name.find(':')) + ":1"})
    EXPECT_FALSE(is_journal_stream(bad.c_str(), fd)) << bad;
  std::fclose(f);
}

}  // namespace
}  // namespace focusdepth
