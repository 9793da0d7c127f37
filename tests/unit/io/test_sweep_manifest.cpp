#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "config/config_error.hpp"
#include "io/sweep_manifest.hpp"
#include "io_test_util.hpp"

using namespace focusdepth;
using focusdepth::testing::TempDir;
using focusdepth::testing::write_text;

namespace {

// A folder with frames a.png, b.png, c.png, d.png and a sweep.yaml whose frames block is `frames`.
struct SweepFolder {
  TempDir dir;
  SweepFolder() {
    for (const char* n : {"a.png", "b.png", "c.png", "d.png"}) cv::imwrite(dir / n, cv::Mat(4, 4, CV_8U, cv::Scalar(7)));
  }
  std::string yaml(const std::string& text) {
    write_text(dir / "sweep.yaml", text);
    return dir / "sweep.yaml";
  }
};

std::string load_error(const std::string& path) {
  try {
    SweepManifest::load(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  ASSERT_FALSE(message.empty()) << "no error was thrown";
  for (const auto& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

}  // namespace

TEST(SweepManifest, LoadsFramesInIndexOrderWithDistancesAndOptics) {
  SweepFolder f;
  const auto path = f.yaml(
      "frames:\n"
      "  - {file: c.png, index: 3, focus_distance_m: 2.0}\n"
      "  - {file: a.png, index: 1, focus_distance_m: 0.5}\n"
      "  - {file: b.png, index: 2, focus_distance_m: 1.0}\n"
      "optics: {focal_length_mm: 25.0, aperture_radius_mm: 3.0}\n");
  const auto m = SweepManifest::load(path);
  ASSERT_EQ(m.frames.size(), 3u);
  EXPECT_EQ(m.frames[0].file, "a.png");
  EXPECT_EQ(m.frames[2].index, 3);
  EXPECT_TRUE(m.has_distances());
  EXPECT_EQ(m.distances_m(), (std::vector<double>{0.5, 1.0, 2.0}));
  ASSERT_TRUE(m.optics.has_value());
  EXPECT_DOUBLE_EQ(m.optics->focal_length_mm, 25.0);
  EXPECT_DOUBLE_EQ(m.optics->aperture_radius_mm, 3.0);
  EXPECT_EQ(m.frame_path(1), f.dir / "b.png");
}

TEST(SweepManifest, WithoutDistancesGivesIndexUnits) {
  SweepFolder f;
  const auto m = SweepManifest::load(
      f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: 5}\n"));
  EXPECT_FALSE(m.has_distances());
  EXPECT_TRUE(m.distances_m().empty());
  EXPECT_FALSE(m.optics.has_value());
}

TEST(SweepManifest, FallingDistancesAreAccepted) {
  SweepFolder f;
  const auto m = SweepManifest::load(f.yaml(
      "frames:\n  - {file: a.png, index: 1, focus_distance_m: 9}\n  - {file: b.png, index: 2, focus_distance_m: 3}\n"
      "  - {file: c.png, index: 3, focus_distance_m: 1}\n"));
  EXPECT_EQ(m.distances_m(), (std::vector<double>{9, 3, 1}));
}

TEST(SweepManifest, SaveRoundTripsAndLeavesNoTemporaryFile) {
  SweepFolder f;
  SweepManifest m;
  m.frames = {{"a.png", 1, 0.55}, {"b.png", 2, 0.6}, {"c.png", 3, 0.65}, {"d.png", 4, 10.0}};
  OpticsParams o;
  o.blur_floor_px = 0.6;
  m.optics = o;
  m.save(f.dir / "out.yaml");
  EXPECT_EQ(focusdepth::testing::entries_in(f.dir.path()), 5u);  // 4 frames + out.yaml
  const auto back = SweepManifest::load(f.dir / "out.yaml");
  ASSERT_EQ(back.frames.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(back.frames[i].file, m.frames[i].file);
    EXPECT_EQ(back.frames[i].index, m.frames[i].index);
    EXPECT_DOUBLE_EQ(*back.frames[i].focus_distance_m, *m.frames[i].focus_distance_m);
  }
  ASSERT_TRUE(back.optics.has_value());
  EXPECT_EQ(*back.optics, o);
}

TEST(SweepManifest, SaveRefusesAnInvalidManifest) {
  SweepFolder f;
  SweepManifest m;
  m.frames = {{"a.png", 1, 1.0}, {"b.png", 2, 1.0}, {"c.png", 3, 2.0}};
  EXPECT_THROW(m.save(f.dir / "out.yaml"), InputError);
  EXPECT_FALSE(std::filesystem::exists(f.dir / "out.yaml"));
}

TEST(SweepManifest, FewerThanThreeFrames) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n");
  expect_mentions(load_error(p), {p, "at least 3 frames", "got 2"});
}

TEST(SweepManifest, MissingFramesKey) {
  SweepFolder f;
  const auto p = f.yaml("frame:\n  - {file: a.png, index: 1}\n");
  expect_mentions(load_error(p), {p, "frames", "missing"});
}

TEST(SweepManifest, UnknownKeyInAFrameNamesTheFrame) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2, focus: 3}\n  - {file: c.png, index: 3}\n");
  expect_mentions(load_error(p), {p + ":3", "frames[1].focus: unknown key", "frame 2 (b.png)"});
}

TEST(SweepManifest, UnknownTopLevelKey) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: 3}\nopticz: {}\n");
  expect_mentions(load_error(p), {p + ":5", "opticz: unknown key"});
}

TEST(SweepManifest, WrongTypeNamesKeyAndFrame) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: three}\n");
  expect_mentions(load_error(p), {p + ":4", "frames[2].index", "expected an integer", "frame 3 (c.png)"});
  const auto q = f.yaml("frames:\n  - {file: a.png, index: 1, focus_distance_m: near}\n  - {file: b.png, index: 2}\n"
                        "  - {file: c.png, index: 3}\n");
  expect_mentions(load_error(q), {"frames[0].focus_distance_m", "expected a number", "frame 1 (a.png)"});
}

TEST(SweepManifest, DuplicateIndex) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: 2}\n");
  expect_mentions(load_error(p), {p + ":4", "duplicate index 2", "frame 3 (c.png)", "frame 2 (b.png)"});
}

TEST(SweepManifest, DuplicateFocusDistance) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: a.png, index: 1, focus_distance_m: 1.0}\n  - {file: b.png, index: 2, focus_distance_m: 1.5}\n"
      "  - {file: c.png, index: 3, focus_distance_m: 1.5}\n");
  expect_mentions(load_error(p), {p + ":4", "duplicate focus distance 1.5", "frame 3 (c.png)", "frame 2 (b.png)"});
}

TEST(SweepManifest, NonMonotonicFocusDistance) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: a.png, index: 1, focus_distance_m: 1.0}\n  - {file: b.png, index: 2, focus_distance_m: 2.0}\n"
      "  - {file: c.png, index: 3, focus_distance_m: 1.5}\n  - {file: d.png, index: 4, focus_distance_m: 3.0}\n");
  expect_mentions(load_error(p), {p + ":4", "breaks the rising order", "frame 3 (c.png)"});
}

TEST(SweepManifest, DistancesForSomeFramesOnly) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1, focus_distance_m: 1.0}\n  - {file: b.png, index: 2}\n"
                        "  - {file: c.png, index: 3, focus_distance_m: 2.0}\n");
  expect_mentions(load_error(p), {"frames[1]", "for every frame or for none", "frame 2 (b.png)"});
}

TEST(SweepManifest, NonPositiveDistance) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1, focus_distance_m: -1.0}\n"
                        "  - {file: b.png, index: 2, focus_distance_m: 1}\n  - {file: c.png, index: 3, focus_distance_m: 2}\n");
  expect_mentions(load_error(p), {p + ":2", "frames[0].focus_distance_m", "out of range"});
}

TEST(SweepManifest, MissingFrameFile) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: gone.png, index: 2}\n  - {file: c.png, index: 3}\n");
  expect_mentions(load_error(p), {p, "gone.png", "does not exist"});
}

TEST(SweepManifest, BadOpticsBlockNamesTheKey) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: 3}\n"
                        "optics: {focal_length_mm: 25.2, colour: red}\n");
  expect_mentions(load_error(p), {p, "optics.colour"});
}

TEST(SweepManifest, YamlSyntaxErrorAndMissingFile) {
  SweepFolder f;
  const auto p = f.yaml("frames: [ {file: a.png\n");
  expect_mentions(load_error(p), {p, "YAML syntax error"});
  expect_mentions(load_error(f.dir / "nope.yaml"), {"nope.yaml", "cannot open"});
}

TEST(SweepManifest, StampsRoundTripInSweepOrder) {
  SweepFolder f;
  const auto p = f.yaml(
      "frames:\n  - {file: c.png, index: 3, stamp_ns: 1797142200010000000}\n"
      "  - {file: a.png, index: 1, stamp_ns: 1797142200000000000}\n"
      "  - {file: b.png, index: 2, stamp_ns: 1797142200005000000}\n");
  const auto m = SweepManifest::load(p);
  ASSERT_TRUE(m.has_stamps());
  EXPECT_EQ(m.stamps_ns(), (std::vector<std::int64_t>{1797142200000000000, 1797142200005000000, 1797142200010000000}));
  m.save(f.dir / "out.yaml");
  EXPECT_EQ(SweepManifest::load(f.dir / "out.yaml").stamps_ns(), m.stamps_ns());
}

TEST(SweepManifest, WithoutStampsHasNone) {
  SweepFolder f;
  const auto m = SweepManifest::load(
      f.yaml("frames:\n  - {file: a.png, index: 1}\n  - {file: b.png, index: 2}\n  - {file: c.png, index: 3}\n"));
  EXPECT_FALSE(m.has_stamps());
  EXPECT_TRUE(m.stamps_ns().empty());
}

TEST(SweepManifest, StampsForSomeFramesOnly) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1, stamp_ns: 10}\n  - {file: b.png, index: 2}\n"
                        "  - {file: c.png, index: 3, stamp_ns: 30}\n");
  expect_mentions(load_error(p), {"frames[1]", "stamp_ns", "for every frame or for none", "frame 2 (b.png)"});
}

TEST(SweepManifest, DecreasingStampNamesTheFrame) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1, stamp_ns: 10}\n  - {file: b.png, index: 2, stamp_ns: 30}\n"
                        "  - {file: c.png, index: 3, stamp_ns: 20}\n");
  expect_mentions(load_error(p), {p + ":4", "stamp_ns", "earlier than the previous frame's", "frame 3 (c.png)"});
}

TEST(SweepManifest, NegativeStamp) {
  SweepFolder f;
  const auto p = f.yaml("frames:\n  - {file: a.png, index: 1, stamp_ns: -5}\n  - {file: b.png, index: 2, stamp_ns: 1}\n"
                        "  - {file: c.png, index: 3, stamp_ns: 2}\n");
  expect_mentions(load_error(p), {"stamp_ns", "frame 1 (a.png)"});
}
