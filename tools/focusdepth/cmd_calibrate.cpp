// focusdepth calibrate -o CAL.yaml: the optics the model needs, from checkerboard sweeps at known distances
// (the thesis's rail experiment of §3.4.1: recorded sweeps, or simulated ones with known true optics), one Ceres
// problem; then, with those optics, the focus response of the few-frame focus measures (focus_response.hpp), which
// `depth --calibration` fits instead of the built-in kernel.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <utility>

#include "calibration/calibration_file.hpp"
#include "calibration/optics_calibration.hpp"
#include "calibration/recorded_target_sweep.hpp"
#include "calibration/target_breathing.hpp"
#include "calibration/target_sweep_renderer.hpp"
#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "focusdepth/depth_cli_options.hpp"
#include "focusdepth/eval/eval_experiments.hpp"
#include "depth/focus_breathing.hpp"
#include "io/atomic_output.hpp"
#include "io/frame_io.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "program/data_dir.hpp"
#include "program/progress.hpp"
#include "focusdepth/sweep_plan_options.hpp"

namespace focusdepth {
namespace {

constexpr double kTargetStepPx = 0.5;  // the target sweeps' depth-of-field step (FocalSweepPlan)

const char* const kUsage =
    "usage: focusdepth calibrate -o OPTICS.yaml [options]\n"
    "Renders a checkerboard target at known distances through the lens powers of the initial optics'\n"
    "depth-of-field-stepped sweep (0.5-10 m, 0.5 px steps), scores each frame with the focus measure, and fits beta "
    "(eq. 3.11,\n"
    "written as lens_separation_mm) and the blur scale s/w with one robust Ceres problem over all target cells and\n"
    "frames. Writes an `optics:` block (every other key from the initial optics) that render, depth and the\n"
    "services read; prints the parameters, their standard errors and the residuals per sweep.\n"
    "With --recorded, the target sweeps are recorded ones (focusdepth record / camera grab): each frame's lens\n"
    "power comes back from its focus_distance_m through the optics the recording used (its manifest's optics:\n"
    "block, else --recording-optics, else the initial optics).\n"
    "Then, with the fitted optics, measures the focus response g(sigma) of the focus measure the model method\n"
    "uses for sweeps of each --response-levels first wavelet level (the few-frame settings of `depth`: level 1 for\n"
    "dense sweeps, 3 for sparse ones): a monotone table over the blur sigma (px) with its uncertainty (jackknife\n"
    "over the target distances), written as `focus_response:` beside `optics:`. `depth --calibration FILE` uses "
    "both.\n"
    "With breathing targets (--breathing on, optics that say breathing: on, or --measure-breathing) every frame is\n"
    "resampled to the target's in-focus geometry before its measure, the target's distance being known.\n"
    "Progress on stderr on a terminal only (FOCUSDEPTH_PROGRESS=1 forces it on, 0 off).\n\n"
    "options:\n"
    "  -o FILE                        output YAML (written atomically)\n"
    "  --recorded D=SWEEP.yaml,...    recorded target sweeps, each with its target distance D in metres\n"
    "  --roi X,Y,W,H                  with --recorded: the target's pixels (default: the whole frame)\n"
    "  --recording-optics FILE        with --recorded: optics the recordings converted powers with\n"
    "  --scene FILE                   target scene (default deploy/scenes/checkerboard.yaml), layer `board`\n"
    "  --distances A,B,...            target distances in metres (default 0.8,1,1.25,1.5,2,3,4: each distance\n"
    "                                 samples the response at other blurs)\n"
    "  --true-optics FILE             the optics the frames are rendered with (a YAML file with an optics: block;\n"
    "                                 default: the scene's optics block, else the defaults)\n"
    "  --initial FILE                 the optics to start from and keep f1, D1, d, R, blur floor of (default: the\n"
    "                                 built-in defaults)\n"
    "  --kernel normal|lognormal      focus-curve kernel of the optics fit (default lognormal)\n"
    "  --response-levels L,...        first wavelet levels to measure the focus response for (default 1,3; 0 =\n"
    "                                 none: an optics-only file)\n"
    "  --psf gaussian|pillbox|pillbox_gaussian|measured:FILE  the rendered defocus PSF (default: the scene's)\n"
    "  --breathing on|off             the targets breathe (focus breathing): rendered so, and each frame is brought\n"
    "                                 to the target's in-focus geometry before its focus measure (default: the\n"
    "                                 initial optics' breathing; with --recorded the recording's optics')\n"
    "  --measure-breathing            measure the optical centre and the stop distance of the breathing from the\n"
    "                                 targets' image scale (frames near focus registered to the sharpest), correct\n"
    "                                 with them, and write them into optics: (optical_center_px, stop_distance_mm)\n"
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

// "1,3" -> the few-frame focus measures of those first levels; "0" -> none.
std::vector<FocusMeasureParams> parse_response_levels(const std::string& text) {
  std::vector<FocusMeasureParams> out;
  if (text == "0") return out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long level = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || level < 1 || level > FocusMeasureParams::kMaxFirstLevel) {
      throw UsageError("--response-levels: '" + item + "' is not a wavelet level 1-" +
                       std::to_string(FocusMeasureParams::kMaxFirstLevel));
    }
    out.push_back(few_frame_focus(static_cast<int>(level)));
  }
  if (out.empty()) throw UsageError("--response-levels: no level given");
  return out;
}

void print_response(const FocusResponse& r) {
  const auto table = r.table();
  double worst = 0;
  for (double u : r.uncertainty) worst = std::max(worst, u);
  std::printf(
      "  focus response (%s): half width %.3f px, %zu nodes to %.1f px, %zu cells, rms %.4f, "
      "uncertainty <= %.4f\n    g at 0.5/1/2/4 px: %.3f %.3f %.3f %.3f\n",
      focus_settings_text(r.focus).c_str(), table->half_width_px(), r.sigma_px.size(), r.sigma_px.back(), r.cells,
      r.rms_residual, worst, table->at(0.5), table->at(1.0), table->at(2.0), table->at(4.0));
}

// The responses of `focus` (one list of sweeps per measure), with the calibrated optics.
std::vector<FocusResponse> measure_responses(const std::vector<std::vector<TargetSweep>>& sweeps,
                                             const std::vector<FocusMeasureParams>& focus, const OpticsParams& optics) {
  std::vector<FocusResponse> out;
  for (std::size_t m = 0; m < focus.size(); ++m) out.push_back(measure_focus_response(sweeps[m], optics, focus[m]));
  return out;
}

void write_calibration(const std::string& out_path, const OpticsParams& optics,
                       const std::vector<FocusResponse>& responses) {
  write_file_atomically(out_path, calibration_yaml(optics, responses));
}

// render_target_sweeps one distance at a time, for the progress line: it seeds distance j's frame k with
// seed + 1000·j + k, so distance j alone from seed + 1000·j renders the same frames.
std::vector<std::vector<TargetSweep>> render_target_sweeps_shown(
    const Scene& scene, std::size_t board, const std::vector<double>& distances, const std::vector<double>& powers,
    const OpticsParams& truth, const std::vector<FocusMeasureParams>& focus, std::uint64_t seed,
    const std::optional<BreathingLaw>& correction, ProgressDisplay& progress) {
  std::vector<std::vector<TargetSweep>> out(focus.size());
  for (std::size_t j = 0; j < distances.size(); ++j) {
    auto one = render_target_sweeps(scene, board, {distances[j]}, powers, truth, focus, seed + 1000 * j, correction);
    for (std::size_t m = 0; m < focus.size(); ++m) out[m].push_back(std::move(one[m].front()));
    progress.advance();
  }
  return out;
}

void print_breathing(const BreathingMeasurement& m, const std::optional<OpticsParams>& truth, cv::Size image) {
  std::printf("  breathing: stop distance %.2f +- %.2f mm", m.stop_m * 1e3, m.stop_stderr_m * 1e3);
  if (truth) std::printf(" (true %.2f)", breathing_stop_m(*truth) * 1e3);
  std::printf(", optical centre %.2f,%.2f +- %.2f,%.2f px", m.center_px.x, m.center_px.y, m.center_stderr_px.x,
              m.center_stderr_px.y);
  if (truth) {
    const BreathingLaw t = BreathingLaw::from_optics(*truth, image);
    std::printf(" (true %.2f,%.2f)", t.center_px.x, t.center_px.y);
  }
  std::printf("\n    %zu frames registered, scale change up to %.2f %%, rms %.5f against the law\n", m.frames,
              100 * m.scale_span, m.scale_rms);
}

// The optics written: the fit's, breathing on when the targets breathed, and the measured law when there is one.
OpticsParams with_breathing(OpticsParams optics, bool breathes, const std::optional<BreathingMeasurement>& m) {
  if (breathes) optics.breathing = true;
  if (m) {
    optics.breathing = true;
    optics.optical_center_px = std::array<double, 2>{m->center_px.x, m->center_px.y};
    optics.stop_distance_mm = m->stop_m * 1e3;
  }
  return optics;
}

// The law the target frames are corrected with: the measured one (with the initial β: the in-focus reference only
// moves the target mask by the β error's scale), else the optics' when they breathe, else none.
std::optional<BreathingLaw> correction_law(const std::optional<BreathingMeasurement>& m, const OpticsParams& optics,
                                           bool breathes, cv::Size image) {
  if (m) return BreathingLaw{m->center_px, m->stop_m, TwoLensOptics(optics).beta_dpt()};
  if (breathes) return BreathingLaw::from_optics(optics, image);
  return std::nullopt;
}

std::optional<bool> breathing_option(const CommandLine& cl) {
  if (!cl.value("--breathing")) return std::nullopt;
  return cl.choice("--breathing", {"on", "off"}, "off") == "on";
}

// --recorded: calibration from sweeps on disk.
int run_recorded(const CommandLine& cl, const std::string& out_path, const OpticsParams& initial,
                 const OpticsCalibrationOptions& options, const std::vector<FocusMeasureParams>& response_focus) {
  for (const char* flag : {"--scene", "--distances", "--true-optics", "--seed", "--psf"}) {
    if (cl.value(flag)) throw UsageError(std::string(flag) + " is for simulated targets; it cannot go with --recorded");
  }
  std::optional<cv::Rect> roi;
  if (const auto text = cl.value("--roi")) roi = parse_roi(*text);
  std::optional<OpticsParams> recording_optics;
  if (const auto file = cl.value("--recording-optics")) recording_optics = optics_from_file(*file);
  std::vector<TargetSweep> sweeps;
  std::vector<std::vector<TargetSweep>> response_sweeps(response_focus.size());
  std::vector<double> distances;
  const auto recorded = parse_recorded(*cl.value("--recorded"));
  const bool measure = cl.flag("--measure-breathing");
  ProgressDisplay progress("calibrate: sweeps loaded, optics fitted, responses",
                           recorded.size() * (measure ? 2 : 1) + 1 + response_focus.size());
  std::vector<SweepManifest> manifests;
  std::vector<OpticsParams> used;
  bool breathes = false;
  for (const auto& [distance, path] : recorded) {
    manifests.push_back(SweepManifest::load(path));
    used.push_back(manifests.back().optics.value_or(recording_optics.value_or(initial)));
    if (const auto b = breathing_option(cl)) used.back().breathing = *b;
    breathes = breathes || used.back().breathing;
  }
  const cv::Size image = load_frame_gray(manifests.front().frame_path(0)).size();
  std::optional<BreathingMeasurement> measured;
  if (measure) {
    std::vector<BreathingFrame> frames;
    for (std::size_t j = 0; j < recorded.size(); ++j) {
      auto f = register_recorded_target(manifests[j], recorded[j].first, used[j], roi, j);
      frames.insert(frames.end(), f.begin(), f.end());
      progress.advance();
    }
    measured = fit_breathing(frames);
  }
  for (std::size_t j = 0; j < recorded.size(); ++j) {
    const double distance = recorded[j].first;
    const auto law = correction_law(measured, used[j], used[j].breathing, image);
    sweeps.push_back(load_target_sweep(manifests[j], distance, used[j], FocusMeasureParams{}, roi, law));
    for (std::size_t m = 0; m < response_focus.size(); ++m)
      response_sweeps[m].push_back(load_target_sweep(manifests[j], distance, used[j], response_focus[m], roi, law));
    distances.push_back(distance);
    progress.advance();
  }
  const OpticsCalibration c = calibrate_optics(sweeps, initial, options);
  progress.advance();
  const std::vector<FocusResponse> responses = measure_responses(response_sweeps, response_focus, c.optics);
  progress.advance(response_focus.size());
  progress.finish();
  write_calibration(out_path, with_breathing(c.optics, breathes, measured), responses);
  print_calibration(c, distances, sweeps.front().lens_power_dpt.size(), options, initial, std::nullopt);
  if (measured) print_breathing(*measured, std::nullopt, image);
  for (const FocusResponse& r : responses) print_response(r);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"-o", true},
                              {"--scene", true},
                              {"--distances", true},
                              {"--true-optics", true},
                              {"--initial", true},
                              {"--kernel", true},
                              {"--seed", true},
                              {"--recorded", true},
                              {"--roi", true},
                              {"--recording-optics", true},
                              {"--response-levels", true},
                              {"--psf", true},
                              {"--breathing", true},
                              {"--measure-breathing", false}});
  cl.expect_positional(0, "");
  const std::string out_path = cl.required("-o");
  OpticsCalibrationOptions options;
  options.kernel = parse_focus_curve_kernel(cl.choice("--kernel", {"normal", "lognormal"}, "lognormal"));
  OpticsParams initial = cl.value("--initial") ? optics_from_file(*cl.value("--initial")) : OpticsParams{};
  const std::optional<bool> breathing = breathing_option(cl);
  const std::vector<FocusMeasureParams> response_focus = parse_response_levels(cl.value_or("--response-levels", "1,3"));
  if (cl.value("--recorded")) return run_recorded(cl, out_path, initial, options, response_focus);
  for (const char* flag : {"--roi", "--recording-optics"}) {
    if (cl.value(flag)) throw UsageError(std::string(flag) + " goes with --recorded");
  }
  const std::string scene_path = cl.value_or("--scene", data_file("scenes/checkerboard.yaml"));
  const std::vector<double> distances = parse_distances(cl.value_or("--distances", "0.8,1,1.25,1.5,2,3,4"));
  const std::uint64_t seed = cl.uint64_value("--seed", 1);

  Scene scene = Scene::load(scene_path);
  if (const auto psf = cl.value("--psf")) scene.psf = parse_psf_option(*psf);
  std::size_t board = 0;
  try {
    board = scene.layer_index("board");
  } catch (const std::out_of_range&) {
    throw InputError(scene_path + ": no layer named `board` (the calibration target)");
  }
  OpticsParams truth =
      cl.value("--true-optics") ? optics_from_file(*cl.value("--true-optics")) : scene.optics.value_or(OpticsParams{});
  if (breathing) truth.breathing = initial.breathing = *breathing;

  // The powers a calibration drives the lens through: the initial optics' sweep (the true β is unknown).
  std::vector<double> powers;
  // Planes 1 px of blur apart (a 0.5 px depth-of-field step, 80 planes for the defaults): the focus response must be
  // sampled near focus, which a 2 px-spaced sweep only sees at its few closest planes (measured on synthetic curves:
  // a flat-topped response comes back 0.19 off from 2 px spacing, 0.008 from 1 px).
  for (const auto& p :
       FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(initial), kSweepNearM, kSweepFarM, kTargetStepPx).planes)
    powers.push_back(p.power_dpt);
  // Rendered once, scored by the optics fit's measure and each response's.
  std::vector<FocusMeasureParams> focus{FocusMeasureParams{}};
  focus.insert(focus.end(), response_focus.begin(), response_focus.end());
  const bool measure = cl.flag("--measure-breathing");
  ProgressDisplay progress("calibrate: sweeps rendered, optics fitted, responses",
                           distances.size() * (measure ? 2 : 1) + 1 + response_focus.size());
  std::optional<BreathingMeasurement> measured;
  if (measure) {
    // Rendered with other noise than the sweeps below (seed + 500): the frames near each target's focus by the
    // initial optics, where registration against the sharpest is reliable.
    std::vector<BreathingFrame> frames;
    const TwoLensOptics guess(initial);
    for (std::size_t j = 0; j < distances.size(); ++j) {
      std::vector<double> near;
      for (double p : powers)
        if (guess.blur_radius_px_at_power(distances[j], p) <= kBreathingRegisterBlurPx) near.push_back(p);
      auto f = register_rendered_target(scene, board, distances[j], near, truth, seed + 500, j);
      frames.insert(frames.end(), f.begin(), f.end());
      progress.advance();
    }
    measured = fit_breathing(frames);
  }
  const auto law = correction_law(measured, initial, initial.breathing, scene.image_size);
  auto sweeps = render_target_sweeps_shown(scene, board, distances, powers, truth, focus, seed, law, progress);
  const OpticsCalibration c = calibrate_optics(sweeps.front(), initial, options);
  progress.advance();
  sweeps.erase(sweeps.begin());
  const std::vector<FocusResponse> responses = measure_responses(sweeps, response_focus, c.optics);
  progress.advance(response_focus.size());
  progress.finish();
  write_calibration(out_path, with_breathing(c.optics, initial.breathing, measured), responses);
  print_calibration(c, distances, powers.size(), options, initial, truth);
  if (measured) print_breathing(*measured, truth, scene.image_size);
  for (const FocusResponse& r : responses) print_response(r);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

const RegisterCommand kRegister{
    {"calibrate",
     "optics and focus response from checkerboard sweeps (recorded or simulated) -> optics:, focus_response:", kUsage,
     run}};

}  // namespace
}  // namespace focusdepth
