// focusdepth depth SWEEP.yaml -o DIR: depth from a recorded or rendered sweep, frame by frame.
#include <iostream>
#include <optional>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "focusdepth/depth_cli_options.hpp"
#include "offline/depth_outputs.hpp"
#include "offline/frame_read_ahead.hpp"
#include "io/frame_io.hpp"
#include "io/sweep_manifest.hpp"
#include "focusdepth/probe_plot.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth depth SWEEP.yaml -o DIR [options]\n"
    "Estimates depth from the focal sweep SWEEP.yaml, loading one frame at a time (focus measure, then the\n"
    "chosen --method: Heisenberg accumulator, per-pixel model fit, or log-parabola). Writes DIR/depth.tiff (float32, "
    "metres, NaN = unknown, +inf = beyond the sweep; frame-index units when the\n"
    "sweep has no focus distances), confidence.tiff, sigma2.tiff (normalised sigma^2, flat curve = 1), depth.png "
    "(colour with a scale bar), all_in_focus.png and\n"
    "depth.yaml. DIR appears whole or not at all.\n\n"
    "options:\n"
    "  -o DIR                         output folder (required)\n"
    "  --probe X,Y                    also DIR/probe_X_Y.png: pixel (X,Y)'s focus curve over the planes (x in\n"
    "                                 diopters; plane index without distances), the method's fit, the chosen\n"
    "                                 depth, and the rule that rejected it if rejected (also printed)\n";

// Frames decoded ahead of the measure: one keeps the decoder busy while a frame is measured, a second absorbs the
// variation of decode time between frames.
constexpr int kDecodeAheadFrames = 2;

int run(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = depth_option_specs();
  specs.push_back({"-o", true});
  specs.push_back({"--probe", true});
  const CommandLine cl(args, specs);
  cl.expect_positional(1, "SWEEP.yaml");
  const std::string out_dir = cl.required("-o");
  SweepDepthOptions defaults;
  defaults.threshold = DepthThreshold::parse(kDefaultThreshold);
  SweepDepthOptions options = depth_options_from(cl, defaults);

  const SweepManifest sweep = SweepManifest::load(cl.positional()[0]);
  // The model method's camera (absent: only heisenberg and gauss can run); --calibration's lens constants override
  // it, the breathing stays the sweep's camera's (CalibrationFile::optics_for).
  options.optics =
      options.calibration ? options.calibration->optics_for(sweep.optics, sweep.path + "'s optics:") : sweep.optics;
  options.method = options.method_for(static_cast<int>(sweep.frames.size()), sweep.has_distances());
  if (!cl.value("--threshold") && options.method == DepthMethod::heisenberg) {
    options.threshold = DepthThreshold::parse(kDefaultHeisenbergThreshold);
  }
  std::vector<double> distances = sweep.distances_m();
  if (options.calibration && !distances.empty())  // the recorded powers focus where the calibrated optics say
    distances = calibrated_distances(distances, sweep.optics.value_or(OpticsParams{}), options.calibration->optics);
  apply_few_frame_focus_defaults(given_focus_options(cl), distances, options);
  std::optional<FocusCurveProbe> probe;
  if (const auto pixel = cl.value("--probe")) {
    probe.emplace(parse_probe_pixel(*pixel), options.focus.stride);
    options.observe_focus_map = probe->observer();
  }
  AtomicOutputDir out(out_dir);
  FrameSizeCheck sizes;
  FrameSource source;
  source.name = [&](int plane) { return sweep.frame_path(static_cast<std::size_t>(plane - 1)); };
  source.load = [&](int plane) {
    const std::string path = source.name(plane);
    cv::Mat frame = load_frame_gray(path);
    sizes.check(frame, path);
    return frame;
  };
  // The next frames decode on a thread of their own while the current one is measured (a bad file is still
  // reported when its plane is reached, as in a sequential run).
  const int planes = static_cast<int>(sweep.frames.size());
  FrameReadAhead ahead(source, planes, kDecodeAheadFrames);
  const SweepDepth result = estimate_sweep_depth(planes, ahead.source(), distances, options);
  stage_depth_outputs(out, result, options, sweep.path);
  std::optional<ProbeReport> probed;
  if (probe) {
    probed = probe->report(result, distances, options);
    out.write_image("probe_" + std::to_string(probed->pixel.x) + "_" + std::to_string(probed->pixel.y) + ".png",
                    draw_probe_plot(*probed));
  }
  out.commit();

  std::cout << "focusdepth depth: " << sweep.frames.size() << " frames " << size_text(result.frame_size) << " from "
            << sweep.path << "; " << describe(options) << "\n";
  print_depth_summary(std::cout, result);
  std::cout << "wrote " << out.dir() << "/{depth.tiff, confidence.tiff, sigma2.tiff, depth.png, "
            << (result.all_in_focus.empty() ? "" : "all_in_focus.png, ") << "depth.yaml"
            << (probed ? ", probe_" + std::to_string(probed->pixel.x) + "_" + std::to_string(probed->pixel.y) + ".png"
                       : "")
            << "}\n";
  if (probed) std::cout << probe_summary(*probed) << "\n";
  return 0;
}

const RegisterCommand kRegister{{"depth", "depth map from a focal sweep (SWEEP.yaml) into a folder", kUsage + std::string(kDepthOptionsUsage), run}};

}  // namespace
}  // namespace focusdepth
