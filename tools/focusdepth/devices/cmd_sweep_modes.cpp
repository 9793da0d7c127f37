// focusdepth sweep-modes: stepped versus continuous (triangle) focal sweeps in the simulator, on the checkerboard
// target at chosen distances: frames per second each mode reaches and the depth error each gives.
//   stepped:    per plane, PwDA on the wire (10 bytes at 115200 baud), the lens settles, one triggered exposure.
//   continuous: the lens runs a triangle in focal power (TriangleSweep), the camera runs free at its full rate; each
//               frame integrates the moving focus over its exposure and is assigned the power its timestamp and
//               the waveform's phase give, with the configured lag (and, to see the cost, a lag mis-estimate).
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "focusdepth/depth_cli_options.hpp"
#include "focusdepth/eval/eval_metrics.hpp"
#include "lens/lens_protocol.hpp"
#include "lens/triangle_sweep.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "offline/parallel_indices.hpp"
#include "program/data_dir.hpp"
#include "sim/scene.hpp"
#include "sim/sensor_noise.hpp"
#include "sim/sweep_renderer.hpp"
#include "offline/sweep_depth.hpp"
#include "focusdepth/sweep_plan_options.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth sweep-modes [options]\n"
    "Renders the checkerboard target at each --distances value twice, once per sweep mode, over the same N planes\n"
    "(evenly in diopters, 0.5-10 m): stepped (set, settle, trigger) and continuous (triangle + free-running camera),\n"
    "estimates depth from each, and prints frames per second, sweep time and the target's depth statistics.\n\n"
    "options:\n"
    "  --scene FILE          the checkerboard scene (default deploy/scenes/checkerboard.yaml; layer 'board')\n"
    "  --distances LIST      target distances in metres (default 2,6)\n"
    "  --planes N            frames per sweep (default 191, the thesis's 5 cm sweep's count)\n"
    "  --camera-fps F        the camera's full free-running rate (default 1000)\n"
    "  --exposure-ms E       exposure per frame (default 0.5)\n"
    "  --settle-ms S         stepped: the lens's settle time per plane (default 5, the thesis's)\n"
    "  --lag-ms L            continuous: how late the lens follows its drive signal (default 2)\n"
    "  --lag-error-ms D      continuous: also run with the lag assumed D ms off (default 0.5; 0 = skip)\n"
    "  --subframes K         continuous: focus samples integrated per exposure (default 4)\n"
    "  --threads N           parallel runs (default: hardware threads)\n";

constexpr double kBaud = 115200.0;
constexpr double kBitsPerByte = 10.0;  // 8N1: start + 8 data + stop

struct ModeRun {
  std::string mode;
  double distance_m = 0;
  double fps = 0, sweep_s = 0;
  RoiStats stats;
};

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(v >= 0.6 && v <= 9.5))
      throw UsageError("--distances: '" + item + "' is not a distance in 0.6..9.5 m");
    out.push_back(v);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

struct Experiment {
  Scene scene;
  std::size_t board = 0;
  int planes = 191;
  double fps = 1000, exposure_s = 0.0005, settle_s = 0.005, lag_s = 0.002;
  int subframes = 4;
  SweepDepthOptions options;

  // The statistics over the board's pixels for one rendered sweep.
  RoiStats measure(const SweepRenderer& renderer, double distance_m, const FrameSource& frames,
                   const std::vector<double>& distances) const {
    const SweepDepth depth = estimate_sweep_depth(planes, frames, distances, options);
    return roi_stats(depth.depth, mask_where_equal(renderer.ground_truth_depth(), distance_m, 1e-4), distance_m);
  }

  ModeRun stepped(double distance_m) const {
    Scene s = scene;
    s.set_layer_distance(board, distance_m);
    const SweepRenderer renderer(s);
    const FocalSweepPlan plan =
        FocalSweepPlan::uniform_diopters(renderer.optics(), kSweepNearM, kSweepFarM, planes);
    FrameSource frames;
    frames.load = [&](int p) { return renderer.render(plan.planes[static_cast<std::size_t>(p - 1)].distance_m, p); };
    frames.name = [](int p) { return "stepped plane " + std::to_string(p); };
    // One plane: the command on the wire, the settle wait, the exposure; never faster than the camera.
    const double command_s = static_cast<double>(set_focal_power_request(15.0, LensFirmware::A).wire.size()) *
                             kBitsPerByte / kBaud;
    const double period = std::max(1.0 / fps, command_s + settle_s + exposure_s);
    ModeRun r{"stepped", distance_m, 1.0 / period, planes * period, {}};
    r.stats = measure(renderer, distance_m, frames, plan.distances_m());
    return r;
  }

  ModeRun continuous(double distance_m, double lag_error_s) const {
    Scene s = scene;
    s.set_layer_distance(board, distance_m);
    const SweepRenderer renderer(s);
    const TwoLensOptics& optics = renderer.optics();
    const double near_dpt = optics.focal_power_dpt(kSweepNearM), far_dpt = optics.focal_power_dpt(kSweepFarM);
    // The falling half (near → far) holds `planes` frames at the camera's rate; the turn-around frames at the top
    // and bottom see a little less range, which the waveform model accounts for.
    const double period = 2.0 * planes / fps;
    const TriangleSweep wave(far_dpt, near_dpt, period);
    const double fall = wave.next_fall_start_s(0.0);
    std::vector<double> assigned_m(static_cast<std::size_t>(planes));
    // Frame k is exposed from t_k: timed so that, with the lag we believe, it sees the falling half k/fps in.
    const double believed_lag = lag_s + lag_error_s;
    const auto exposure_start = [&](int k) { return fall + believed_lag + k / fps; };
    for (int k = 0; k < planes; ++k) {
      const double p = wave.frame_power(exposure_start(k), exposure_s, believed_lag);
      assigned_m[static_cast<std::size_t>(k)] = optics.plane_for_focal_power_m(p);
    }
    FrameSource frames;
    frames.load = [&](int plane) {
      // What the sensor integrates: the lens (lag_s behind its drive) sampled at K instants across the exposure.
      const double start = exposure_start(plane - 1) - lag_s;
      cv::Mat sum = cv::Mat::zeros(renderer.image_size(), CV_32F);
      for (int j = 0; j < subframes; ++j)
        sum += renderer.render_irradiance_at_power(wave.power_at(start + exposure_s * (j + 0.5) / subframes));
      return apply_sensor_noise(sum / subframes, s.noise, static_cast<std::uint64_t>(plane) * 7919u + s.seed);
    };
    frames.name = [](int p) { return "continuous frame " + std::to_string(p); };
    char mode[64];
    std::snprintf(mode, sizeof mode, lag_error_s == 0 ? "continuous" : "continuous, lag off %+.2f ms", lag_error_s * 1e3);
    ModeRun r{mode, distance_m, fps, 0.5 * period, {}};
    r.stats = measure(renderer, distance_m, frames, assigned_m);
    return r;
  }
};

int run(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = depth_option_specs();
  for (const char* v : {"--scene", "--distances", "--planes", "--camera-fps", "--exposure-ms", "--settle-ms", "--lag-ms",
                        "--lag-error-ms", "--subframes", "--threads"})
    specs.push_back({v, true});
  const CommandLine cl(args, specs);
  cl.expect_positional(0, "");
  SweepDepthOptions defaults;
  defaults.threshold = DepthThreshold::parse("fixed:0.05");  // as `focusdepth eval` runs the checkerboard
  defaults.all_in_focus = false;

  Experiment e;
  e.scene = Scene::load(cl.value_or("--scene", data_file("scenes/checkerboard.yaml")));
  e.board = e.scene.layer_index("board");
  e.options = depth_options_from(cl, defaults);
  e.planes = cl.int_value("--planes", e.planes, 5, 2000);
  e.fps = cl.double_value("--camera-fps", e.fps, 1.0, 1e6);
  e.exposure_s = cl.double_value("--exposure-ms", 0.5, 0.001, 1000.0) / 1e3;
  if (e.exposure_s >= 1.0 / e.fps) throw UsageError("--exposure-ms must be shorter than a frame at --camera-fps");
  e.settle_s = cl.double_value("--settle-ms", 5.0, 0.0, 1000.0) / 1e3;
  e.lag_s = cl.double_value("--lag-ms", 2.0, 0.0, 1000.0) / 1e3;
  const double lag_error_s = cl.double_value("--lag-error-ms", 0.5, -100.0, 100.0) / 1e3;
  e.subframes = cl.int_value("--subframes", e.subframes, 1, 64);
  const std::vector<double> distances = parse_list(cl.value_or("--distances", "2,6"));
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = static_cast<unsigned>(cl.int_value("--threads", static_cast<int>(hw), 1, 64));

  const int modes = lag_error_s != 0 ? 3 : 2;
  std::vector<ModeRun> runs(distances.size() * static_cast<std::size_t>(modes));
  cv::setNumThreads(1);  // the runs go in parallel, each single-threaded inside
  parallel_indices(runs.size(), threads, [&](std::size_t i) {
    const double d = distances[i / static_cast<std::size_t>(modes)];
    const int m = static_cast<int>(i % static_cast<std::size_t>(modes));
    runs[i] = m == 0 ? e.stepped(d) : e.continuous(d, m == 1 ? 0.0 : lag_error_s);
  });

  std::printf("checkerboard %s, %d planes 0.5-10 m even in diopters, camera %.0f fps, exposure %.3f ms, settle %.1f ms, "
              "lens lag %.1f ms\n",
              e.scene.path.c_str(), e.planes, e.fps, e.exposure_s * 1e3, e.settle_s * 1e3, e.lag_s * 1e3);
  std::printf("%-32s %6s %8s %9s %8s %9s %8s %8s\n", "mode", "dist_m", "fps", "sweep_ms", "mean_m", "stddev_m",
              "error_%", "cover_%");
  for (const auto& r : runs)
    std::printf("%-32s %6.2f %8.1f %9.1f %8.3f %9.3f %8.2f %8.1f\n", r.mode.c_str(), r.distance_m, r.fps,
                r.sweep_s * 1e3, r.stats.mean, r.stats.stddev, r.stats.error * 100.0, r.stats.coverage * 100.0);
  return 0;
}

const RegisterCommand kRegister{
    {"sweep-modes", "stepped vs continuous (triangle) focal sweeps in the simulator: fps and depth error",
     kUsage + std::string(kDepthOptionsUsage), run}};

}  // namespace
}  // namespace focusdepth
