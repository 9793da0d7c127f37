// focusdepth calibrate -o OPTICS.yaml: the optics the model needs, from checkerboard sweeps at known distances
// (the thesis's rail experiment of §3.4.1: recorded sweeps, or simulated ones with known true optics), one Ceres
// problem.
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <utility>

#include "calibration/optics_calibration.hpp"
#include "calibration/recorded_target_sweep.hpp"
#include "calibration/target_sweep_renderer.hpp"
#include "command.hpp"
#include "command_line.hpp"
#include "io/atomic_output.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "program/data_dir.hpp"
#include "sweep_plan_options.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth calibrate -o OPTICS.yaml [options]\n"
    "Renders a checkerboard target at known distances through the lens powers of the initial optics'\n"
    "depth-of-field-stepped sweep (0.5-10 m), scores each frame with the focus measure, and fits beta (eq. 3.11,\n"
    "written as lens_separation_mm) and the blur scale s/w with one robust Ceres problem over all target cells and\n"
    "frames. Writes an `optics:` block (every other key from the initial optics) that render, depth and the\n"
    "services read; prints the parameters, their standard errors and the residuals per sweep.\n"
    "With --recorded, the target sweeps are recorded ones (focusdepth record / camera grab): each frame's lens\n"
    "power comes back from its focus_distance_m through the optics the recording used (its manifest's optics:\n"
    "block, else --recording-optics, else the initial optics).\n\n"
    "options:\n"
    "  -o FILE                        output YAML (written atomically)\n"
    "  --recorded D=SWEEP.yaml,...    recorded target sweeps, each with its target distance D in metres\n"
    "  --roi X,Y,W,H                  with --recorded: the target's pixels (default: the whole frame)\n"
    "  --recording-optics FILE        with --recorded: optics the recordings converted powers with\n"
    "  --scene FILE                   target scene (default deploy/scenes/checkerboard.yaml), layer `board`\n"
    "  --distances A,B,...            target distances in metres (default 0.8,1.5,3)\n"
    "  --true-optics FILE             the optics the frames are rendered with (a YAML file with an optics: block;\n"
    "                                 default: the scene's optics block, else the defaults)\n"
    "  --initial FILE                 the optics to start from and keep f1, D1, d, R, blur floor of (default: the\n"
    "                                 built-in defaults)\n"
    "  --kernel normal|lognormal      focus-curve kernel (default lognormal)\n"
    "  --seed N                       noise seed (default 1)\n";

OpticsParams optics_from_file(const std::string& path) {
  YamlSection root = YamlSection::load_file(path);
  YamlSection s = root.section("optics", true);
  return OpticsParams::from_yaml(s);
}

double parse_distance(const std::string& item, const std::string& flag) {
  char* end = nullptr;
  const double d = std::strtod(item.c_str(), &end);
  if (item.empty() || *end != '\0' || !(d > 0) || !std::isfinite(d)) {
    throw UsageError(flag + ": '" + item + "' is not a positive distance in metres");
  }
  return d;
}

std::vector<double> parse_distances(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(parse_distance(item, "--distances"));
  if (out.size() < 2) throw UsageError("--distances: at least two target distances are needed");
  return out;
}

// "0.8=a/sweep.yaml,1.5=b/sweep.yaml" -> (distance, path) pairs.
std::vector<std::pair<double, std::string>> parse_recorded(const std::string& text) {
  std::vector<std::pair<double, std::string>> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq + 1 == item.size()) {
      throw UsageError("--recorded: '" + item + "' is not DISTANCE_M=SWEEP.yaml");
    }
    out.emplace_back(parse_distance(item.substr(0, eq), "--recorded"), item.substr(eq + 1));
  }
  if (out.size() < 2) throw UsageError("--recorded: at least two target distances are needed");
  return out;
}

cv::Rect parse_roi(const std::string& text) {
  int v[4] = {};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 || v[0] < 0 || v[1] < 0 ||
      v[2] <= 0 || v[3] <= 0) {
    throw UsageError("--roi: '" + text + "' is not X,Y,W,H in pixels (W, H > 0)");
  }
  return {v[0], v[1], v[2], v[3]};
}

void print_calibration(const OpticsCalibration& c, const std::vector<double>& distances, std::size_t frames,
                       const OpticsCalibrationOptions& options, const OpticsParams& initial,
                       const std::optional<OpticsParams>& truth) {
  const auto truth_of = [&](double value) {
    char text[48];
    std::snprintf(text, sizeof text, "true %.5f, ", value);
    return truth ? std::string(text) : std::string();
  };
  std::printf("focusdepth calibrate: %zu target sweeps of %zu frames (%s kernel), %zu cells, %zu residuals\n",
              distances.size(), frames, focus_curve_kernel_name(options.kernel).c_str(), c.cells, c.residuals);
  std::printf("  beta               %.5f +- %.5f dpt   (%sinitial %.5f)\n", c.beta_dpt, c.beta_stderr_dpt,
              truth ? truth_of(TwoLensOptics(*truth).beta_dpt()).c_str() : "", TwoLensOptics(initial).beta_dpt());
  std::printf("  lens_separation_mm %.4f +- %.4f      (%sinitial %.4f)\n", c.optics.lens_separation_mm,
              c.lens_separation_stderr_mm, truth ? truth_of(truth->lens_separation_mm).c_str() : "",
              initial.lens_separation_mm);
  std::printf("  blur scale s/w     %.3f +- %.3f per dpt (R/d %.1f if w were the blur floor", c.blur_scale_per_dpt,
              c.blur_scale_stderr_per_dpt, c.r_over_d_at_floor);
  if (truth) std::printf("; true R/d %.1f", truth->aperture_radius_mm / (truth->pixel_pitch_um * 1e-3));
  std::printf(")\n  residual rms %.4f (normalised focus units); per sweep:", c.rms_residual);
  for (std::size_t j = 0; j < distances.size(); ++j) std::printf(" %.2f m %.4f", distances[j], c.sweep_rms[j]);
  std::printf("\n  %s\n", c.solver_report.c_str());
}

void write_optics(const std::string& out_path, const OpticsParams& optics) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "optics" << YAML::Value;
  optics.write_yaml(y);
  y << YAML::EndMap;
  write_file_atomically(out_path, std::string(y.c_str()) + "\n");
}

// --recorded: calibration from sweeps on disk.
int run_recorded(const CommandLine& cl, const std::string& out_path, const OpticsParams& initial,
                 const OpticsCalibrationOptions& options) {
  for (const char* flag : {"--scene", "--distances", "--true-optics", "--seed"}) {
    if (cl.value(flag)) throw UsageError(std::string(flag) + " is for simulated targets; it cannot go with --recorded");
  }
  std::optional<cv::Rect> roi;
  if (const auto text = cl.value("--roi")) roi = parse_roi(*text);
  std::optional<OpticsParams> recording_optics;
  if (const auto file = cl.value("--recording-optics")) recording_optics = optics_from_file(*file);
  std::vector<TargetSweep> sweeps;
  std::vector<double> distances;
  for (const auto& [distance, path] : parse_recorded(*cl.value("--recorded"))) {
    const SweepManifest manifest = SweepManifest::load(path);
    const OpticsParams used = manifest.optics.value_or(recording_optics.value_or(initial));
    sweeps.push_back(load_target_sweep(manifest, distance, used, FocusMeasureParams{}, roi));
    distances.push_back(distance);
  }
  const OpticsCalibration c = calibrate_optics(sweeps, initial, options);
  write_optics(out_path, c.optics);
  print_calibration(c, distances, sweeps.front().lens_power_dpt.size(), options, initial, std::nullopt);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"-o", true}, {"--scene", true}, {"--distances", true}, {"--true-optics", true},
                              {"--initial", true}, {"--kernel", true}, {"--seed", true}, {"--recorded", true},
                              {"--roi", true}, {"--recording-optics", true}});
  cl.expect_positional(0, "");
  const std::string out_path = cl.required("-o");
  OpticsCalibrationOptions options;
  options.kernel = parse_focus_curve_kernel(cl.choice("--kernel", {"normal", "lognormal"}, "lognormal"));
  const OpticsParams initial = cl.value("--initial") ? optics_from_file(*cl.value("--initial")) : OpticsParams{};
  if (cl.value("--recorded")) return run_recorded(cl, out_path, initial, options);
  for (const char* flag : {"--roi", "--recording-optics"}) {
    if (cl.value(flag)) throw UsageError(std::string(flag) + " goes with --recorded");
  }
  const std::string scene_path = cl.value_or("--scene", data_file("scenes/checkerboard.yaml"));
  const std::vector<double> distances = parse_distances(cl.value_or("--distances", "0.8,1.5,3"));
  const std::uint64_t seed = cl.uint64_value("--seed", 1);

  const Scene scene = Scene::load(scene_path);
  std::size_t board = 0;
  try {
    board = scene.layer_index("board");
  } catch (const std::out_of_range&) {
    throw InputError(scene_path + ": no layer named `board` (the calibration target)");
  }
  const OpticsParams truth = cl.value("--true-optics") ? optics_from_file(*cl.value("--true-optics"))
                                                       : scene.optics.value_or(OpticsParams{});

  // The powers a calibration drives the lens through: the initial optics' sweep (the true β is unknown).
  std::vector<double> powers;
  for (const auto& p : FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(initial), kSweepNearM, kSweepFarM).planes)
    powers.push_back(p.power_dpt);
  const auto sweeps = render_target_sweeps(scene, board, distances, powers, truth, FocusMeasureParams{}, seed);
  const OpticsCalibration c = calibrate_optics(sweeps, initial, options);
  write_optics(out_path, c.optics);
  print_calibration(c, distances, powers.size(), options, initial, truth);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

const RegisterCommand kRegister{
    {"calibrate", "optics (beta, blur scale) from checkerboard sweeps (recorded or simulated) -> an optics: block",
     kUsage, run}};

}  // namespace
}  // namespace focusdepth
