#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../error_of.hpp"
#include "config/config_error.hpp"
#include "depth_fit/depth_fit_core.hpp"

using namespace focusdepth;
using namespace std::chrono_literals;
using Clock = DepthFitCore::Clock;

namespace {

constexpr int kPlanes = 5;
const std::vector<double> kDistances{1.0, 2.0, 3.0, 4.0, 5.0};

// A focus measure whose peak is at `peak` for every cell: a narrow bump over the planes.
PlaneMeasure measure(std::uint32_t sweep, int plane, int peak, std::uint64_t stamp = 1000) {
  PlaneMeasure m;
  m.sweep_id = sweep;
  m.plane_index = plane;
  const double d = plane - peak;
  m.fm = cv::Mat(4, 6, CV_32F, cv::Scalar(static_cast<float>(std::exp(-d * d))));
  m.frame_stamp_ns = stamp + static_cast<std::uint64_t>(plane);
  return m;
}

SweepPlanInfo plan(std::uint32_t sweep) { return {sweep, kPlanes, kDistances}; }

DepthFitConfig config(double timeout_s = 2.0) {
  DepthFitConfig c;
  c.sweep_timeout_s = timeout_s;
  c.refine = false;
  return c;
}

}  // namespace

TEST(DepthFitCore, CompleteSweepInAnyOrderGivesDepthOfPeak) {
  DepthFitCore core(config());
  const Clock::time_point t0{};
  EXPECT_TRUE(core.on_sweep_info(plan(7), t0).empty());
  std::vector<SweepResult> done;
  for (int plane : {4, 1, 5, 2}) {
    EXPECT_TRUE(core.on_measure(measure(7, plane, 3), t0 + 10ms).empty());
  }
  done = core.on_measure(measure(7, 3, 3), t0 + 20ms);
  ASSERT_EQ(done.size(), 1u);
  const SweepResult& r = done[0];
  EXPECT_EQ(r.sweep_id, 7u);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.reason, "complete");
  EXPECT_EQ(r.frames_used, kPlanes);
  EXPECT_EQ(r.frames_expected, kPlanes);
  EXPECT_TRUE(r.missing_planes.empty());
  EXPECT_EQ(r.first_frame_stamp_ns, 1001u);
  EXPECT_EQ(r.last_frame_stamp_ns, 1005u);
  ASSERT_EQ(r.map.depth.size(), cv::Size(6, 4));
  EXPECT_TRUE(r.map.metric);
  EXPECT_FLOAT_EQ(r.map.depth.at<float>(2, 3), 3.0f);
  EXPECT_EQ(core.sweeps_in_flight(), 0u);
  EXPECT_EQ(core.counters().sweeps_complete, 1u);
}

TEST(DepthFitCore, ConcurrentSweepsKeptApartById) {
  DepthFitCore core(config());
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  core.on_sweep_info(plan(2), t0);
  std::vector<SweepResult> done;
  for (int plane = 1; plane <= kPlanes; ++plane) {
    for (auto& r : core.on_measure(measure(1, plane, 2), t0)) done.push_back(std::move(r));
    for (auto& r : core.on_measure(measure(2, plane, 4), t0)) done.push_back(std::move(r));
  }
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].sweep_id, 1u);
  EXPECT_FLOAT_EQ(done[0].map.depth.at<float>(0, 0), 2.0f);
  EXPECT_EQ(done[1].sweep_id, 2u);
  EXPECT_FLOAT_EQ(done[1].map.depth.at<float>(0, 0), 4.0f);
}

TEST(DepthFitCore, MeasuresBeforeSweepInfoAreHeld) {
  DepthFitCore core(config());
  const Clock::time_point t0{};
  for (int plane = 1; plane <= kPlanes; ++plane) EXPECT_TRUE(core.on_measure(measure(3, plane, 5), t0).empty());
  auto done = core.on_sweep_info(plan(3), t0);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].complete);
  EXPECT_FLOAT_EQ(done[0].map.depth.at<float>(1, 1), 5.0f);
}

TEST(DepthFitCore, TimeoutFinishesIncompleteWithMissingPlanes) {
  DepthFitCore core(config(0.5));
  const Clock::time_point t0{};
  core.on_sweep_info(plan(9), t0);
  core.on_measure(measure(9, 1, 2), t0);
  core.on_measure(measure(9, 2, 2), t0);
  core.on_measure(measure(9, 4, 2), t0);
  EXPECT_TRUE(core.on_timer(t0 + 400ms).empty());
  auto done = core.on_timer(t0 + 500ms);
  ASSERT_EQ(done.size(), 1u);
  const SweepResult& r = done[0];
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.reason, "timeout");
  EXPECT_EQ(r.frames_used, 3);
  EXPECT_EQ(r.frames_expected, kPlanes);
  EXPECT_EQ(r.missing_planes, (std::vector<int>{3, 5}));
  EXPECT_FALSE(r.map.depth.empty());
  EXPECT_EQ(core.counters().sweeps_incomplete, 1u);
  // A straggler of the finished sweep is rejected, not started as a new sweep.
  EXPECT_THROW(core.on_measure(measure(9, 3, 2), t0 + 600ms), InputError);
  EXPECT_EQ(core.sweeps_in_flight(), 0u);
}

TEST(DepthFitCore, TimeoutWithoutSweepInfoIsReportedEmpty) {
  DepthFitCore core(config(0.5));
  const Clock::time_point t0{};
  core.on_measure(measure(4, 1, 1), t0);
  auto done = core.on_timer(t0 + 1s);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0].complete);
  EXPECT_EQ(done[0].frames_used, 0);
  EXPECT_TRUE(done[0].map.depth.empty());
  EXPECT_NE(done[0].reason.find("no SweepInfo"), std::string::npos);
}

TEST(DepthFitCore, TooManySweepsEvictsTheOldestAsIncomplete) {
  DepthFitConfig c = config();
  c.max_sweeps_in_flight = 2;
  DepthFitCore core(c);
  const Clock::time_point t0{};
  core.on_sweep_info(plan(1), t0);
  core.on_sweep_info(plan(2), t0 + 1ms);
  core.on_measure(measure(1, 1, 1), t0 + 2ms);
  auto done = core.on_sweep_info(plan(3), t0 + 3ms);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].sweep_id, 1u);
  EXPECT_FALSE(done[0].complete);
  EXPECT_EQ(done[0].reason, "evicted");
  EXPECT_EQ(core.sweeps_in_flight(), 2u);
}

TEST(DepthFitCore, BadSamplesAreRejectedAndCounted) {
  DepthFitCore core(config());
  const Clock::time_point t0{};
  core.on_sweep_info(plan(5), t0);
  core.on_measure(measure(5, 1, 1), t0);
  EXPECT_THROW(core.on_measure(measure(5, 1, 1), t0), InputError);   // repeated plane
  EXPECT_THROW(core.on_measure(measure(5, 6, 1), t0), InputError);   // outside the plan
  PlaneMeasure wrong_size = measure(5, 2, 1);
  wrong_size.fm = cv::Mat(3, 3, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(core.on_measure(wrong_size, t0), InputError);
  PlaneMeasure wrong_type = measure(5, 2, 1);
  wrong_type.fm = cv::Mat(4, 6, CV_8U, cv::Scalar(1));
  EXPECT_THROW(core.on_measure(wrong_type, t0), InputError);
  EXPECT_THROW(core.on_sweep_info(plan(5), t0), InputError);          // repeated SweepInfo
  EXPECT_THROW(core.on_sweep_info({6, 0, {}}, t0), InputError);        // no planes
  EXPECT_THROW(core.on_sweep_info({6, 3, {1.0, 2.0}}, t0), InputError);  // distance count
  EXPECT_EQ(core.counters().errors, 7u);
  EXPECT_EQ(core.counters().measures, 1u);
  try {
    core.on_measure(measure(5, 6, 1), t0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep 5 plane 6"), std::string::npos) << e.what();
  }
}

TEST(DepthFitCore, ConfigFromYamlRejectsUnknownKeysAndBadThreshold) {
  auto good = YamlSection::from_string("method: heisenberg\nthreshold: fixed:0.4\nsweep_timeout_s: 1.5\n", "l.yaml");
  const DepthFitConfig c = DepthFitConfig::from_yaml(good);
  EXPECT_EQ(c.threshold.kind, DepthThreshold::Kind::fixed);
  EXPECT_DOUBLE_EQ(c.sweep_timeout_s, 1.5);
  auto unknown = YamlSection::from_string("sweep_timeout: 1\n", "l.yaml");
  EXPECT_THROW(DepthFitConfig::from_yaml(unknown), ConfigError);
  auto method = YamlSection::from_string("method: gaussian_fit\n", "l.yaml");
  EXPECT_THROW(DepthFitConfig::from_yaml(method), ConfigError);
  auto threshold = YamlSection::from_string("threshold: sometimes\n", "l.yaml");
  try {
    DepthFitConfig::from_yaml(threshold);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("threshold"), std::string::npos);
  }
}

// depth_fit.threads: read and range-checked, and the maps of a sweep the same for any count.
TEST(DepthFitCore, ThreadsAreConfiguredAndDoNotChangeTheMap) {
  auto three = YamlSection::from_string("threads: 3\n", "l.yaml");
  EXPECT_EQ(DepthFitConfig::from_yaml(three).threads, 3);
  EXPECT_EQ(DepthFitConfig{}.threads, 2);
  auto none = YamlSection::from_string("threads: 0\n", "l.yaml");
  EXPECT_NE(test::error_of([&] { DepthFitConfig::from_yaml(none); }).find("threads"), std::string::npos);

  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(4);  // the accumulator takes at most OpenCV's count
  std::vector<DepthMap> maps;
  for (const int threads : {1, 3}) {
    DepthFitConfig c = config();
    c.method = DepthMethod::heisenberg;
    c.refine = true;
    c.threshold = DepthThreshold::parse("auto");
    c.threads = threads;
    DepthFitCore core(c);
    core.on_sweep_info(plan(1), Clock::time_point{});
    std::vector<SweepResult> done;
    for (int plane = 1; plane <= kPlanes; ++plane) {
      PlaneMeasure m = measure(1, plane, 3);
      m.fm = cv::Mat(41, 23, CV_32F);
      for (int i = 0; i < m.fm.rows * m.fm.cols; ++i) {  // a peak on plane 2, 3 or 4 and a bit of texture per cell
        const double d = plane - (2 + i % 3) - 0.1 * (i % 7);
        m.fm.at<float>(i) = static_cast<float>(std::exp(-d * d) + 0.01 * (i % 5));
      }
      done = core.on_measure(m, Clock::time_point{});
    }
    ASSERT_EQ(done.size(), 1u);
    maps.push_back(done[0].map);
  }
  cv::setNumThreads(opencv_threads);
  EXPECT_GT(maps[0].coverage, 0.0);
  for (const auto& [a, b] : {std::pair{maps[0].depth, maps[1].depth}, {maps[0].confidence, maps[1].confidence}}) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
  }
}

TEST(DepthFitCore, CalibrationFileIsLoadedRelativeToTheConfiguration) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fd_depth_fit_calibration";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cal.yaml") << "optics: {lens_separation_mm: 110.4}\n"
                                     "focus_response:\n"
                                     "  - focus: {first_level: 3, window: 32}\n"
                                     "    sigma_px: [0, 1, 2, 4]\n    response: [1, 0.9, 0.4, 0]\n"
                                     "    uncertainty: [0, 0.01, 0.01, 0]\n";
  std::ofstream(dir / "bad.yaml") << "optics: {lens_separation_mm: 110.4}\nfocus_response: [{sigma_px: [0, 1]}]\n";
  auto good = YamlSection::from_string("method: model\ncalibration_file: cal.yaml\n", (dir / "d.yaml").string());
  const DepthFitConfig c = DepthFitConfig::from_yaml(good, OpticsParams{});
  ASSERT_NE(c.calibration, nullptr);
  EXPECT_DOUBLE_EQ(c.calibration->optics.lens_separation_mm, 110.4);
  ASSERT_EQ(c.calibration->responses.size(), 1u);
  EXPECT_NE(c.calibration->response_for_level(3), nullptr);
  EXPECT_EQ(c.calibration->response_for_level(1), nullptr);
  // A deployment whose camera breathes with a calibration that says it does not: refused at start, naming both.
  std::ofstream(dir / "still.yaml") << "optics: {lens_separation_mm: 110.4, breathing: off}\n";
  OpticsParams breathing;
  breathing.breathing = true;
  auto still = YamlSection::from_string("calibration_file: still.yaml\n", (dir / "d.yaml").string());
  try {
    DepthFitConfig::from_yaml(still, breathing);
    ADD_FAILURE() << "no error for a calibration contradicting the deployment's breathing";
  } catch (const ConfigError& e) {
    for (const char* named : {"calibration_file", "still.yaml", "d.yaml's optics:", "breathing"})
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
  }
  auto silent = YamlSection::from_string("calibration_file: cal.yaml\n", (dir / "d.yaml").string());
  EXPECT_NO_THROW(DepthFitConfig::from_yaml(silent, breathing));
  for (const char* bad : {"calibration_file: bad.yaml\n", "calibration_file: nowhere.yaml\n"}) {
    auto section = YamlSection::from_string(bad, (dir / "d.yaml").string());
    try {
      DepthFitConfig::from_yaml(section);
      FAIL() << "no error for " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("calibration_file"), std::string::npos) << e.what();
    }
  }
}
