// focusdepth eval: accuracy against the thesis's experiments (simulated) and the HCI14 focal stacks.
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "command.hpp"
#include "command_line.hpp"
#include "depth_cli_options.hpp"
#include "offline/depth_outputs.hpp"
#include "eval/eval_experiments.hpp"
#include "eval/eval_report.hpp"
#include "offline/parallel_indices.hpp"
#include "program/data_dir.hpp"
#include "sim/scene.hpp"
#include "sweep_plan_options.hpp"
#include "eval/thesis_results.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

// Heisenberg rejection (normalised σ², flat curve = 1) for the simulated experiments (with the end-peak rule) and
// for HCI14. fixed:0.05 measured best on the simulated scenes with the focus module's defaults: looser lets the
// defocus spread of edges into flat regions through (they peak at far planes), stricter empties 6-8 m, whose true
// curves are wide in index units (the depth of field spans ~40 planes of 5 cm there). The variable form of
// section 3.2.3 cannot help: those false peaks claim far depths, where it is most lenient.
constexpr const char* kThesisThreshold = "fixed:0.05";
constexpr const char* kHci14Threshold = "fixed:0.2";
constexpr std::uint64_t kEvalSeed = 1;  // the published tables' noise seed (--seed)

const char* const kUsage =
    "usage: focusdepth eval [--thesis] [--hci14 DIR] [--quick] [options]\n"
    "Runs the accuracy experiments and prints each table beside the published figures.\n"
    "  thesis part (simulated, deploy/scenes): the 30 cm checkerboard at 1.0-8.0 m (thesis Appendix B, Table B.1:\n"
    "    every 10 cm to 6 m, then every 20 cm) and the three objects at 1, 2, 4 m (Table 3.1); 5 cm sweep 0.5-10 m,\n"
    "    VWC levels 1+2, Heisenberg rejection. With --method model|gauss: the board on 40 depth-of-field-stepped\n"
    "    frames beside Table B.2, and Table 3.1 as Heisenberg on the 5 cm sweep against the method on 10 frames.\n"
    "  HCI14 part: the 7 focal stacks, correlation / RMSE / affine RMSE against gt_index.tiff at full coverage and\n"
    "    with Heisenberg rejection, beside the peers' means.\n"
    "With neither --thesis nor --hci14 both parts run (HCI14 from ../shared/data/hci14 beside the repository, skipped\n"
    "with a note when absent).\n\n"
    "options:\n"
    "  --thesis                       run the simulated thesis experiments\n"
    "  --hci14 DIR                    run HCI14 from DIR\n"
    "  --quick                        checkerboard at 1, 1.5, 2, 3, 4, 5, 6, 7, 8 m only\n"
    "  --board-distances LIST         checkerboard at these distances only (metres, comma-separated, 0.6-9.5)\n"
    "  --scenes DIR                   scene folder (default: deploy/scenes, share/focusdepth/scenes installed)\n"
    "  --threads N                    parallel sweeps (default: hardware threads)\n"
    "  --seed S                       sensor-noise seed of the simulated sweeps (default 1: the tables quoted in\n"
    "                                 the README; other seeds show how much of a figure is the noise's)\n"
    "  --hci14-threshold SPEC         rejection for HCI14 (default fixed:0.2; index units)\n"
    "  --psf P                        render the thesis part's scenes with the defocus PSF P: gaussian (the\n"
    "                                 scenes' default), pillbox, pillbox_gaussian, measured:FILE (a profile\n"
    "                                 table, common/sim/defocus_psf.hpp)\n"
    "  --optics FILE                  render and estimate with these optics (a YAML file holding the optics\n"
    "                                 block's keys) instead of the scenes' own; the sweeps' planes follow them\n"
    "  --breathing on|off             focus breathing in the rendered frames (default: the scenes', off)\n";

// HCI14 is not shipped: it is looked for beside the source tree (or the working directory) only.
std::string find_repository_dir(const std::string& relative) {
  const std::vector<fs::path> roots = {fs::path(FOCUSDEPTH_SOURCE_DIR), fs::current_path()};
  for (const auto& r : roots)
    if (fs::exists(r / relative)) return (r / relative).lexically_normal().string();
  return (fs::path(FOCUSDEPTH_SOURCE_DIR) / relative).lexically_normal().string();
}

std::vector<double> checkerboard_distances(const CommandLine& cl) {
  // The sweep spans 0.5-10 m; a board nearer than 0.6 m or beyond 9.5 m would peak at its end planes.
  if (auto d = cl.double_list("--board-distances", 0.6, 9.5); !d.empty()) return d;
  if (cl.flag("--quick")) return {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  std::vector<double> d;
  for (const auto& row : thesis_table_b1()) d.push_back(row.distance_cm / 100.0);
  return d;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

FocalSweepPlan thesis_sweep(const Scene& scene) {
  return FocalSweepPlan::uniform_distance(TwoLensOptics(scene.optics.value_or(OpticsParams{})), kSweepNearM,
                                          kSweepFarM, kSweepStepM);
}

// The thesis's few-frame sweeps (§3.3.4, fig. 3-26): the depth-of-field-stepped plan (40 planes, 1 px), sub-sampled.
FocalSweepPlan few_frame_sweep(const Scene& scene, int frames) {
  return FocalSweepPlan::depth_of_field_stepped(TwoLensOptics(scene.optics.value_or(OpticsParams{})), kSweepNearM,
                                                kSweepFarM)
      .subsampled(frames);
}

bool few_frame_method(const SweepDepthOptions& o) { return o.method && *o.method != DepthMethod::heisenberg; }

// The options `plan` runs with: a few-frame method's focus defaults follow the plan's spacing (sweep_focus_level.hpp).
SweepDepthOptions options_for_plan(SweepDepthOptions o, const GivenFocusOptions& given, const Scene& scene,
                                   const FocalSweepPlan& plan) {
  if (!o.optics) o.optics = scene.optics.value_or(OpticsParams{});  // what run_simulated_sweep renders with
  apply_few_frame_focus_defaults(given, plan.distances_m(), o);
  return o;
}

Scene load_scene(const std::string& scenes, const char* file, const SimulatorOverrides& simulator) {
  Scene scene = Scene::load((fs::path(scenes) / file).string());
  simulator.apply(scene);
  return scene;
}

void run_checkerboard(const std::string& scenes, const SweepDepthOptions& given_options, const GivenFocusOptions& given,
                      const std::vector<double>& distances, unsigned threads, std::uint64_t seed,
                      const SimulatorOverrides& simulator) {
  const Scene scene = load_scene(scenes, "checkerboard.yaml", simulator);
  std::printf("simulator: %s\n", describe_simulator(scene).c_str());
  const std::size_t board = scene.layer_index("board");
  // Appendix B: Heisenberg on the 5 cm sweep (Table B.1), the model on 40 variable-interval frames (Table B.2).
  const bool few = few_frame_method(given_options);
  const FocalSweepPlan plan = few ? few_frame_sweep(scene, 40) : thesis_sweep(scene);
  const SweepDepthOptions options = options_for_plan(given_options, given, scene, plan);
  std::vector<TargetDistanceResult> results(distances.size());
  const auto t0 = std::chrono::steady_clock::now();
  parallel_indices(distances.size(), threads, [&](std::size_t i) {
    results[i] = run_target_at_distance(scene, board, distances[i], plan, options, seed);
  });
  print_checkerboard_table(stdout, results, {describe(options), plan.size(), seconds_since(t0)},
                           few ? ThesisBoardTable::model_b2 : ThesisBoardTable::heisenberg_b1,
                           few ? "depth-of-field-stepped sweep" : "5 cm sweep");
}

void run_three_objects(const std::string& scenes, const SweepDepthOptions& given_options,
                       const GivenFocusOptions& given, const SweepDepthOptions& dense_options, std::uint64_t seed,
                       const SimulatorOverrides& simulator) {
  const Scene scene = load_scene(scenes, "three_objects.yaml", simulator);
  std::vector<double> distances;
  for (const auto& row : thesis_table_3_1()) distances.push_back(row.distance_m);
  if (few_frame_method(given_options)) {  // Table 3.1 as the thesis made it: Heisenberg on 200 frames, the model on 10
    const FocalSweepPlan dense_plan = thesis_sweep(scene), few_plan = few_frame_sweep(scene, 10);
    const SweepDepthOptions options = options_for_plan(given_options, given, scene, few_plan);
    SimulatedRun dense_run, few_run;
    double dense_s = 0, few_s = 0;
    std::thread dense_job([&] {
      const auto t = std::chrono::steady_clock::now();
      dense_run = run_simulated_sweep(scene, dense_plan, dense_options, seed);
      dense_s = seconds_since(t);
    });
    const auto t = std::chrono::steady_clock::now();
    few_run = run_simulated_sweep(scene, few_plan, options, seed);
    few_s = seconds_since(t);
    dense_job.join();
    print_model_three_objects_table(stdout, object_stats(dense_run, distances),
                                    {describe(dense_options), dense_plan.size(), dense_s},
                                    object_stats(few_run, distances), {describe(options), few_plan.size(), few_s});
    return;
  }
  const FocalSweepPlan plan = thesis_sweep(scene);
  const SweepDepthOptions options = options_for_plan(given_options, given, scene, plan);
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedRun run = run_simulated_sweep(scene, plan, options, seed);
  print_three_objects_table(stdout, object_stats(run, distances), run.result.grid.coverage,
                            {describe(options), plan.size(), seconds_since(t0)});
}

void run_hci14(const std::string& root, const SweepDepthOptions& options, const DepthThreshold& rejection,
               unsigned threads) {
  const std::vector<std::string> dirs = hci14_scene_dirs(root);
  if (dirs.empty()) throw InputError(root + ": no HCI14 scene folders (with a sweep.yaml) in it");
  std::vector<Hci14Result> results(dirs.size());
  const auto t0 = std::chrono::steady_clock::now();
  parallel_indices(dirs.size(), threads,
                   [&](std::size_t i) { results[i] = run_hci14_scene(dirs[i], options, rejection); });
  SweepDepthOptions shown = options;  // as run: full coverage, then this rejection without the end-peak rule
  shown.threshold = rejection;
  shown.reject_end_peaks = false;
  print_hci14_table(stdout, root, results, {describe(shown), 0, seconds_since(t0)});
}

SimulatorOverrides simulator_overrides(const CommandLine& cl) {
  SimulatorOverrides s;
  if (const auto psf = cl.value("--psf")) s.psf = parse_psf_option(*psf);
  if (const auto optics = cl.value("--optics")) s.optics = load_optics_file(*optics);
  if (const auto b = cl.value("--breathing")) {
    if (*b != "on" && *b != "off") throw UsageError("--breathing: expected on or off, got '" + *b + "'");
    s.breathing = *b == "on";
  }
  return s;
}

int run(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = depth_option_specs();
  for (const char* f : {"--thesis", "--quick"}) specs.push_back({f, false});
  for (const char* v : {"--hci14", "--scenes", "--threads", "--hci14-threshold", "--seed", "--psf", "--optics",
                        "--breathing", "--board-distances"})
    specs.push_back({v, true});
  const CommandLine cl(args, specs);
  cl.expect_positional(0, "");
  SweepDepthOptions defaults;
  defaults.threshold = DepthThreshold::parse(kThesisThreshold);
  SweepDepthOptions options = depth_options_from(cl, defaults);
  // eval compares like with like: Heisenberg unless --method asks otherwise (its tables are the thesis's Heisenberg
  // experiments); with --method model|gauss the thesis part runs the few-frame sweeps the thesis used for the model.
  if (!options.method) options.method = DepthMethod::heisenberg;
  if (few_frame_method(options) && !cl.value("--threshold")) options.threshold = DepthThreshold{};
  const GivenFocusOptions given = given_focus_options(cl);  // the thesis part applies the few-frame defaults per plan
  DepthThreshold hci14_rejection;
  try {
    hci14_rejection = DepthThreshold::parse(cl.value_or("--hci14-threshold", kHci14Threshold));
  } catch (const InputError& e) {
    throw UsageError(std::string("--hci14-threshold: ") + e.what());
  }
  const SimulatorOverrides simulator = simulator_overrides(cl);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = static_cast<unsigned>(cl.int_value("--threads", static_cast<int>(hw), 1, 64));
  const bool thesis = cl.flag("--thesis") || !cl.value("--hci14");
  // HCI14 has no focus distances: only Heisenberg runs there, so a few-frame method runs the thesis part only
  // unless --hci14 asks (and then fails with the method's message).
  const bool hci14 = cl.value("--hci14") || (!cl.flag("--thesis") && !few_frame_method(options));
  const std::string scenes = cl.value_or("--scenes", data_file("scenes"));
  const std::string hci14_dir = cl.value_or("--hci14", find_repository_dir("../shared/data/hci14"));

  // The sweeps run in parallel; each one single-threaded inside so that the threads do not oversubscribe.
  cv::setNumThreads(1);
  if (hci14 && !fs::is_directory(hci14_dir)) {
    if (!thesis) throw InputError(hci14_dir + ": HCI14 folder not found");
    std::printf("note: HCI14 folder %s not found; the HCI14 part is skipped (give it with --hci14 DIR)\n",
                hci14_dir.c_str());
  }
  if (thesis) {
    if (!fs::is_directory(scenes)) throw InputError(scenes + ": scene folder not found (give it with --scenes DIR)");
    const auto seed = static_cast<std::uint64_t>(cl.int_value("--seed", static_cast<int>(kEvalSeed), 0, 1 << 30));
    run_checkerboard(scenes, options, given, checkerboard_distances(cl), threads, seed, simulator);
    SweepDepthOptions dense = defaults;  // the thesis's Heisenberg run, for Table 3.1 beside a few-frame method
    dense.method = DepthMethod::heisenberg;
    run_three_objects(scenes, options, given, dense, seed, simulator);
  }
  apply_few_frame_focus_defaults(given, {}, options);  // HCI14 has no distances: no first level from them
  if (hci14 && fs::is_directory(hci14_dir)) run_hci14(hci14_dir, options, hci14_rejection, threads);
  std::fflush(stdout);
  return 0;
}

const RegisterCommand kRegister{
    {"eval", "accuracy vs the thesis's tables (simulated) and the HCI14 focal stacks",
     kUsage + std::string(kDepthOptionsUsage) + "  (--threshold applies to the thesis part; default fixed:0.05)\n", run}};

}  // namespace
}  // namespace focusdepth
