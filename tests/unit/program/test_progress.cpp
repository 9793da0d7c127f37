#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "program/progress.hpp"

using namespace focusdepth;

namespace {

// What a ProgressDisplay wrote, through a real FILE (the display writes with stdio).
class CapturedStream {
 public:
  CapturedStream() : file_(std::tmpfile()) {}
  ~CapturedStream() { std::fclose(file_); }
  std::FILE* file() const { return file_; }
  std::string text() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string s;
    for (int c; (c = std::fgetc(file_)) != EOF;) s += static_cast<char>(c);
    return s;
  }

 private:
  std::FILE* file_;
};

// A clock the test moves by hand.
struct FakeClock {
  double t = 100.0;
  ProgressDisplay::Clock clock() {
    return [this] { return t; };
  }
};

ProgressDisplay::Settings settings(const CapturedStream& out, FakeClock& clock, bool terminal = true) {
  ProgressDisplay::Settings s;
  s.out = out.file();
  s.enabled = terminal;
  s.clock = clock.clock();
  s.redraw_interval_s = 0.2;
  return s;
}

}  // namespace

TEST(Progress, FormatShowsDoneTotalPercentRateAndEta) {
  // 12 of 70 in 4 s: 3 per second, 58 left → 19.3 s.
  EXPECT_EQ(format_progress("board", 12, 70, 4.0), "board  12/70   17 %  3/s  ETA 0:19");
  EXPECT_EQ(format_progress("frames", 150, 200, 10.0), "frames  150/200   75 %  15/s  ETA 0:03");
  EXPECT_EQ(format_progress("x", 1, 1000, 4.0), "x  1/1000    0 %  0.25/s  ETA 1:06:36");
}

TEST(Progress, FormatBeforeAnyUnitHasNoRateNorEta) {
  EXPECT_EQ(format_progress("board", 0, 70, 3.0), "board  0/70    0 %  -/s  ETA -");
  EXPECT_EQ(format_progress("board", 5, 70, 0.0), "board  5/70    7 %  -/s  ETA -");
}

TEST(Progress, FormatOfUnknownTotalIsTheCountAndRate) {
  EXPECT_EQ(format_progress("samples", 40, 0, 8.0), "samples  40  5/s  0:08");
}

TEST(Progress, FormatDuration) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(59.4), "0:59");
  EXPECT_EQ(format_duration(725), "12:05");
  EXPECT_EQ(format_duration(3723), "1:02:03");
  EXPECT_EQ(format_duration(-1), "-");
}

TEST(Progress, RedrawsInPlaceAtMostOncePerIntervalAndEndsWithANewline) {
  CapturedStream out;
  FakeClock clock;
  {
    ProgressDisplay p("render", 4, settings(out, clock));
    clock.t += 0.05;
    p.advance();  // too soon after the first draw: not drawn
    clock.t += 0.95;
    p.advance();  // 2 in 1 s
    clock.t += 1.0;
    p.advance();  // 3 in 2 s
    p.advance();  // complete: drawn at once
  }
  const std::string expected =
      "\rrender  0/4    0 %  -/s  ETA -"
      "\rrender  2/4   50 %  2/s  ETA 0:01"
      "\rrender  3/4   75 %  1.5/s  ETA 0:01"
      "\rrender  4/4  100 %  2/s  ETA 0:00  "  // blanks the longer 1.5/s line
      "\rrender  4/4  100 %  2/s  ETA 0:00\n";
  EXPECT_EQ(out.text(), expected);
}

TEST(Progress, AShorterLineBlanksTheTailOfTheLongerOneBeforeIt) {
  CapturedStream out;
  FakeClock clock;
  ProgressDisplay p("n", 0, settings(out, clock));  // "n  0  -/s  0:00"
  clock.t += 1;
  p.advance(100);  // "n  100  100/s  0:01"
  clock.t += 99;
  p.advance(1);  // "n  101  1/s  1:40": two characters shorter
  const std::string text = out.text();
  const std::string last = text.substr(text.rfind('\r') + 1);
  EXPECT_EQ(last, "n  101  1/s  1:40" + std::string(2, ' '));
}

TEST(Progress, QuietWhenNotATerminal) {
  CapturedStream out;
  FakeClock clock;
  {
    ProgressDisplay p("eval", 3, settings(out, clock, false));
    for (int i = 0; i < 3; ++i) {
      clock.t += 1;
      p.advance();
    }
    EXPECT_EQ(p.done(), 3u);
    p.finish();
  }
  EXPECT_EQ(out.text(), "");
}

TEST(Progress, EnvironmentForcesItOnOrOffWhateverTheStream) {
  CapturedStream out;  // a file: not a terminal
  unsetenv("FOCUSDEPTH_PROGRESS");
  EXPECT_FALSE(progress_wanted(out.file()));
  setenv("FOCUSDEPTH_PROGRESS", "1", 1);
  EXPECT_TRUE(progress_wanted(out.file()));
  setenv("FOCUSDEPTH_PROGRESS", "0", 1);
  EXPECT_FALSE(progress_wanted(out.file()));
  unsetenv("FOCUSDEPTH_PROGRESS");
}

TEST(Progress, CountsEveryUnitFromManyThreads) {
  CapturedStream out;
  ProgressDisplay::Settings s;
  s.out = out.file();
  s.enabled = true;
  s.redraw_interval_s = 0;  // every advance draws: the most contention on the stream
  {
    ProgressDisplay p("sweeps", 4000, s);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) p.advance();
      });
    for (auto& t : threads) t.join();
    EXPECT_EQ(p.done(), 4000u);
  }
  const std::string text = out.text();
  // Every draw whole (no interleaved halves): each starts with \r and names the label once.
  std::size_t draws = 0, labels = 0;
  for (std::size_t i = 0; (i = text.find('\r', i)) != std::string::npos; ++i) ++draws;
  for (std::size_t i = 0; (i = text.find("sweeps", i)) != std::string::npos; ++i) ++labels;
  EXPECT_EQ(draws, labels);
  EXPECT_NE(text.find("sweeps  4000/4000  100 %"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
}

TEST(Progress, ClearBlanksTheLineAndTheNextAdvanceRedrawsItAtOnce) {
  CapturedStream out;
  FakeClock clock;
  ProgressDisplay p("record", 0, settings(out, clock));
  clock.t += 0.05;
  p.clear();     // another line is about to be printed
  p.advance(0);  // within the redraw interval, but the line was blanked: drawn again
  p.advance(0);  // now within the interval: not drawn
  const std::string line = "record  0  -/s  0:00";
  EXPECT_EQ(out.text(), "\r" + line + "\r" + std::string(line.size(), ' ') + "\r" + "\r" + line);
}
