// focusdepth calibrate -o OPTICS.yaml: the optics the model needs, from checkerboard sweeps at known distances
// (simulated here: the thesis's rail experiment of §3.4.1 with known true optics), one Ceres problem.
#include <cstdio>
#include <sstream>

#include "calibration/optics_calibration.hpp"
#include "calibration/target_sweep_renderer.hpp"
#include "command.hpp"
#include "command_line.hpp"
#include "io/atomic_output.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sweep_plan_options.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth calibrate -o OPTICS.yaml [options]\n"
    "Renders a checkerboard target at known distances through the lens powers of the initial optics'\n"
    "depth-of-field-stepped sweep (0.5-10 m), scores each frame with the focus measure, and fits beta (eq. 3.11,\n"
    "written as lens_separation_mm) and the blur scale s/w with one robust Ceres problem over all target cells and\n"
    "frames. Writes an `optics:` block (every other key from the initial optics) that render, depth and the\n"
    "services read; prints the parameters, their standard errors and the residuals per sweep.\n\n"
    "options:\n"
    "  -o FILE                        output YAML (written atomically)\n"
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

std::vector<double> parse_distances(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(d > 0) || !std::isfinite(d)) {
      throw UsageError("--distances: '" + item + "' is not a positive distance in metres");
    }
    out.push_back(d);
  }
  if (out.size() < 2) throw UsageError("--distances: at least two target distances are needed");
  return out;
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"-o", true}, {"--scene", true}, {"--distances", true}, {"--true-optics", true},
                              {"--initial", true}, {"--kernel", true}, {"--seed", true}});
  cl.expect_positional(0, "");
  const std::string out_path = cl.required("-o");
  const std::string scene_path =
      cl.value_or("--scene", std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/checkerboard.yaml");
  const std::vector<double> distances = parse_distances(cl.value_or("--distances", "0.8,1.5,3"));
  OpticsCalibrationOptions options;
  options.kernel = parse_focus_curve_kernel(cl.choice("--kernel", {"normal", "lognormal"}, "lognormal"));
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
  const OpticsParams initial = cl.value("--initial") ? optics_from_file(*cl.value("--initial")) : OpticsParams{};

  // The powers a calibration drives the lens through: the initial optics' sweep (the true β is unknown).
  std::vector<double> powers;
  for (const auto& p : FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(initial), kSweepNearM, kSweepFarM).planes)
    powers.push_back(p.power_dpt);
  const auto sweeps = render_target_sweeps(scene, board, distances, powers, truth, FocusMeasureParams{}, seed);
  const OpticsCalibration c = calibrate_optics(sweeps, initial, options);

  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "optics" << YAML::Value;
  c.optics.write_yaml(y);
  y << YAML::EndMap;
  write_file_atomically(out_path, std::string(y.c_str()) + "\n");

  std::printf("focusdepth calibrate: %zu target sweeps of %zu frames (%s kernel), %zu cells, %zu residuals\n",
              sweeps.size(), powers.size(), focus_curve_kernel_name(options.kernel).c_str(), c.cells, c.residuals);
  std::printf("  beta               %.5f +- %.5f dpt   (true %.5f, initial %.5f)\n", c.beta_dpt, c.beta_stderr_dpt,
              TwoLensOptics(truth).beta_dpt(), TwoLensOptics(initial).beta_dpt());
  std::printf("  lens_separation_mm %.4f +- %.4f      (true %.4f, initial %.4f)\n", c.optics.lens_separation_mm,
              c.lens_separation_stderr_mm, truth.lens_separation_mm, initial.lens_separation_mm);
  std::printf("  blur scale s/w     %.3f +- %.3f per dpt (R/d %.1f if w were the blur floor; true R/d %.1f)\n",
              c.blur_scale_per_dpt, c.blur_scale_stderr_per_dpt, c.r_over_d_at_floor,
              truth.aperture_radius_mm / (truth.pixel_pitch_um * 1e-3));
  std::printf("  residual rms %.4f (normalised focus units); per sweep:", c.rms_residual);
  for (std::size_t j = 0; j < sweeps.size(); ++j) std::printf(" %.2f m %.4f", distances[j], c.sweep_rms[j]);
  std::printf("\n  %s\nwrote %s\n", c.solver_report.c_str(), out_path.c_str());
  return 0;
}

const RegisterCommand kRegister{
    {"calibrate", "optics (beta, blur scale) from simulated checkerboard sweeps -> an optics: block", kUsage, run}};

}  // namespace
}  // namespace focusdepth
