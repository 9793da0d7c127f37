#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "config/config_error.hpp"
#include "io/atomic_output.hpp"
#include "io_test_util.hpp"

using namespace focusdepth;
using focusdepth::testing::entries_in;
using focusdepth::testing::TempDir;
namespace fs = std::filesystem;

TEST(AtomicOutputDir, CommitMovesEveryFileIntoANewFolder) {
  TempDir d;
  const std::string out = d / "result";
  {
    AtomicOutputDir o(out);
    o.write_text("a.txt", "alpha");
    o.write_image("b.png", cv::Mat(3, 3, CV_8U, cv::Scalar(9)));
    EXPECT_FALSE(fs::exists(out)) << "nothing may appear before commit";
    const auto paths = o.commit();
    ASSERT_EQ(paths.size(), 2u);
    EXPECT_EQ(paths[0], (fs::path(out) / "a.txt").string());
  }
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "a.txt"));
  EXPECT_EQ(cv::imread((fs::path(out) / "b.png").string(), cv::IMREAD_UNCHANGED).at<std::uint8_t>(1, 1), 9);
  EXPECT_EQ(entries_in(out), 2u);
  EXPECT_EQ(entries_in(d.path()), 1u) << "the staging folder must be gone";
}

TEST(AtomicOutputDir, FailureMidwayLeavesNoPartialFiles) {
  TempDir d;
  const std::string out = d / "result";
  try {
    AtomicOutputDir o(out);
    o.write_text("depth.txt", "half of the output");
    o.write_image("depth.png", cv::Mat(3, 3, CV_8U, cv::Scalar(1)));
    throw InputError("frame 7: corrupt");  // the run fails after writing two of its files
  } catch (const InputError&) {
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries_in(d.path()), 0u) << "no staging folder or temporary file may be left";
}

TEST(AtomicOutputDir, FailureInAnExistingFolderKeepsItsOldFiles) {
  TempDir d;
  const std::string out = d / "result";
  fs::create_directories(out);
  focusdepth::testing::write_text((fs::path(out) / "depth.txt").string(), "old");
  {
    AtomicOutputDir o(out);
    o.write_text("depth.txt", "new");
    o.write_text("extra.txt", "new");
  }  // not committed
  EXPECT_EQ(entries_in(out), 1u);
  std::ifstream in((fs::path(out) / "depth.txt").string());
  std::string s;
  in >> s;
  EXPECT_EQ(s, "old");
  EXPECT_EQ(entries_in(d.path()), 1u);
}

TEST(AtomicOutputDir, CommitIntoAnExistingFolderReplacesFiles) {
  TempDir d;
  const std::string out = d / "result";
  fs::create_directories(out);
  focusdepth::testing::write_text((fs::path(out) / "depth.txt").string(), "old");
  AtomicOutputDir o(out);
  o.write_text("depth.txt", "new");
  o.commit();
  std::ifstream in((fs::path(out) / "depth.txt").string());
  std::string s;
  in >> s;
  EXPECT_EQ(s, "new");
  EXPECT_EQ(entries_in(d.path()), 1u);
}

TEST(AtomicOutputDir, UnwritableImageIsAnInputErrorAndLeavesNothing) {
  TempDir d;
  {
    AtomicOutputDir o(d / "result");
    EXPECT_THROW(o.write_image("depth.unknownformat", cv::Mat(3, 3, CV_8U)), InputError);
  }
  EXPECT_EQ(entries_in(d.path()), 0u);
}

TEST(AtomicOutputDir, RejectsAPathThatIsAFile) {
  TempDir d;
  focusdepth::testing::write_text(d / "file", "x");
  EXPECT_THROW(AtomicOutputDir(d / "file"), InputError);
}

TEST(WriteFileAtomically, WritesWholeFileAndNoTemporary) {
  TempDir d;
  write_file_atomically(d / "sub/x.yaml", "a: 1\n");
  std::ifstream in(d / "sub/x.yaml");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "a: 1\n");
  EXPECT_EQ(entries_in(d.path() / "sub"), 1u);
  EXPECT_THROW(write_image_atomically(d / "y.nosuchformat", cv::Mat(2, 2, CV_8U)), InputError);
  EXPECT_EQ(entries_in(d.path()), 1u);
}

namespace {
// The pid of a process that has exited (and been reaped): no process has it, for the moment of the test.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}
}  // namespace

// A run killed before its commit leaves its staging folder (and a half-written temporary); the next run beside it
// removes them. Those of a live process stay: it may still commit.
TEST(AtomicOutputDir, AKilledRunsStagingIsRemovedByTheNextRun) {
  TempDir d;
  const std::string dead = std::to_string(dead_pid()), live = std::to_string(::getppid());
  fs::create_directories(d.path() / (".out.partial-" + dead + "-0"));
  focusdepth::testing::write_text((d.path() / (".out.partial-" + dead + "-0") / "frame_001.png").string(), "half");
  fs::create_directories(d.path() / (".out.partial-" + live + "-3"));
  focusdepth::testing::write_text(d / (".x.tmp-" + dead + "-1.yaml"), "a:");
  fs::create_directories(d.path() / ".out.partial-notapid-0");  // not our name: left alone
  {
    AtomicOutputDir out(d / "out");
    out.write_text("a.txt", "a");
    out.commit();
  }
  EXPECT_FALSE(fs::exists(d.path() / (".out.partial-" + dead + "-0")));
  EXPECT_TRUE(fs::exists(d.path() / (".out.partial-" + live + "-3")));
  EXPECT_TRUE(fs::exists(d.path() / ".out.partial-notapid-0"));
  write_file_atomically(d / "x.yaml", "a: 1\n");
  EXPECT_FALSE(fs::exists(d / (".x.tmp-" + dead + "-1.yaml")));
  EXPECT_TRUE(fs::exists(d / "out/a.txt"));
}
