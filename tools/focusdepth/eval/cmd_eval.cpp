// focusdepth eval: accuracy against the thesis's experiments (simulated) and the HCI14 focal stacks.
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "focusdepth/depth_cli_options.hpp"
#include "focusdepth/eval/eval_csv.hpp"
#include "focusdepth/eval/eval_experiments.hpp"
#include "focusdepth/eval/eval_hci14_loo.hpp"
#include "focusdepth/eval/eval_plot.hpp"
#include "focusdepth/eval/eval_reliability.hpp"
#include "focusdepth/eval/eval_report.hpp"
#include "focusdepth/eval/eval_structure.hpp"
#include "io/atomic_output.hpp"
#include "offline/depth_outputs.hpp"
#include "offline/parallel_indices.hpp"
#include "program/data_dir.hpp"
#include "program/progress.hpp"
#include "sim/scene.hpp"
#include "focusdepth/sweep_plan_options.hpp"
#include "focusdepth/eval/thesis_results.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

// Heisenberg rejection (normalised σ², flat curve = 1) for the simulated experiments (with the end-peak rule) and
// for HCI14. fixed:0.05 measured best on the simulated scenes with the focus module's defaults: looser lets the
// defocus spread of edges into flat regions through (they peak at far planes), stricter empties 6-8 m, whose true
// curves are wide in index units (the depth of field spans ~40 planes of 5 cm there). The variable form of
// section 3.2.3 cannot help: those false peaks claim far depths, where it is most lenient.
constexpr const char* kThesisThreshold = "fixed:0.05";
// HCI14's was chosen on the same 7 stacks it reports (in-sample): --leave-one-out chooses it (and the focus
// settings) without the stack measured, and is the figure the README quotes.
constexpr const char* kHci14Threshold = "fixed:0.2";
constexpr std::uint64_t kEvalSeed = 1;  // the published tables' noise seed (--seed)

const char* const kUsage =
    "usage: focusdepth eval [--thesis] [--hci14 DIR] [--structure] [--quick] [options]\n"
    "Runs the accuracy experiments and prints each table beside the published figures.\n"
    "  thesis part (simulated, deploy/scenes): the 30 cm checkerboard at 1.0-8.0 m (thesis Appendix B, Table B.1:\n"
    "    every 10 cm to 6 m, then every 20 cm) and the three objects at 1, 2, 4 m (Table 3.1); 5 cm sweep 0.5-10 m,\n"
    "    VWC levels 1+2, Heisenberg rejection. With --method model|gauss: the board on 40 depth-of-field-stepped\n"
    "    frames beside Table B.2, and Table 3.1 as Heisenberg on the 5 cm sweep against the method on 10 frames.\n"
    "  HCI14 part: the 7 focal stacks, correlation / RMSE / affine RMSE against gt_index.tiff at full coverage and\n"
    "    with Heisenberg rejection, beside the peers' means.\n"
    "  structure part: a real scene's measured depth (Middlebury Aloe from opencv-doc, 1.2-4 m) with its photograph,\n"
    "    mean abs rel error and coverage for Heisenberg (191 planes; --threshold, default auto, and none) and the\n"
    "    model (10 frames); --quick renders it 160 px wide instead of 320.\n"
    "With none of --thesis, --hci14, --structure all parts run (HCI14 from ../shared/data/hci14 beside the\n"
    "repository, skipped with a note when absent).\n\n"
    "options:\n"
    "  --thesis                       run the simulated thesis experiments\n"
    "  --hci14 DIR                    run HCI14 from DIR\n"
    "  --structure                    run the real-structure scene\n"
    "  --quick                        checkerboard at 1, 1.5, 2, 3, 4, 5, 6, 7, 8 m only\n"
    "  --board-distances LIST         checkerboard at these distances only (metres, comma-separated, 0.6-9.5)\n"
    "  --scenes DIR                   scene folder (default: deploy/scenes, share/focusdepth/scenes installed)\n"
    "  --threads N                    parallel sweeps (default: hardware threads)\n"
    "  --seed S                       sensor-noise seed of the simulated sweeps (default 1: the tables quoted in\n"
    "                                 the README; other seeds show how much of a figure is the noise's)\n"
    "  --hci14-threshold SPEC         rejection for HCI14 (default fixed:0.2; index units)\n"
    "  --leave-one-out                HCI14 by leave-one-scene-out: the focus setting and rejection of each\n"
    "                                 held-out stack chosen on the others from a grid (eval_hci14_loo.hpp); the\n"
    "                                 focus options, --filter and --hci14-threshold are then the grid's, not\n"
    "                                 given (the grid includes --filter none and median:3/5/7)\n"
    "  --psf P                        render the thesis part's scenes with the defocus PSF P: gaussian (the\n"
    "                                 scenes' default), pillbox, pillbox_gaussian, measured:FILE (a profile\n"
    "                                 table, common/sim/defocus_psf.hpp)\n"
    "  --optics FILE                  render and estimate with these optics (a YAML file holding the optics\n"
    "                                 block's keys) instead of the scenes' own; the sweeps' planes follow them\n"
    "  --breathing on|off             focus breathing in the rendered frames (default: the scenes', off)\n"
    "  --out DIR                      also write the tables as CSV (checkerboard.csv, three_objects.csv,\n"
    "                                 hci14.csv: ours and the published figures in columns; with\n"
    "                                 --leave-one-out hci14_loo.csv, every figure of its grid) and accuracy.png\n"
    "                                 (error and coverage against distance beside the thesis's); DIR appears\n"
    "                                 whole or not at all (default: nothing written)\n"
    "Progress (done/total, rate, ETA) goes to stderr on a terminal only; FOCUSDEPTH_PROGRESS=1 forces it on, 0 off.\n";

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

FocalSweepPlan few_frame_sweep(const Scene& scene, int frames) {
  return few_frame_plan(TwoLensOptics(scene.optics.value_or(OpticsParams{})), frames);
}

bool few_frame_method(const SweepDepthOptions& o) { return o.method && *o.method != DepthMethod::heisenberg; }

// The options `plan` runs with: a few-frame method's focus defaults follow the plan's spacing (sweep_focus_level.hpp).
SweepDepthOptions options_for_plan(SweepDepthOptions o, const GivenFocusOptions& given, const Scene& scene,
                                   const FocalSweepPlan& plan) {
  if (!o.optics) o.optics = scene.optics.value_or(OpticsParams{});  // what run_simulated_sweep renders with
  apply_few_frame_focus_defaults(given, plan.distances_m(), o);
  return o;
}

// What --out DIR gets: the tables as CSV and the accuracy plot's data, filled in as the parts run.
struct EvalOutputs {
  std::vector<CsvTable> tables;
  AccuracyPlotData plot;
};

void write_eval_outputs(AtomicOutputDir& out, const EvalOutputs& outputs, bool thesis) {
  for (const CsvTable& t : outputs.tables) out.write_text(t.name + ".csv", t.text());
  if (thesis) out.write_image("accuracy.png", draw_accuracy_plot(outputs.plot));
  for (const std::string& path : out.commit()) std::printf("wrote %s\n", path.c_str());
}

// Each plane measured advances `progress`: a sweep takes seconds, so counting planes gives a rate and an ETA from the
// start (ProgressDisplay is thread-safe: the parallel sweeps share it).
SweepDepthOptions counting_planes(SweepDepthOptions o, ProgressDisplay& progress) {
  o.observe_focus_map = [&progress](int, const cv::Mat&) { progress.advance(); };
  return o;
}

Scene load_scene(const std::string& scenes, const char* file, const SimulatorOverrides& simulator) {
  Scene scene = Scene::load((fs::path(scenes) / file).string());
  simulator.apply(scene);
  return scene;
}

void run_checkerboard(const std::string& scenes, const SweepDepthOptions& given_options, const GivenFocusOptions& given,
                      const std::vector<double>& distances, unsigned threads, std::uint64_t seed,
                      const SimulatorOverrides& simulator, EvalOutputs& outputs) {
  const Scene scene = load_scene(scenes, "checkerboard.yaml", simulator);
  std::printf("simulator: %s\n", describe_simulator(scene).c_str());
  const std::size_t board = scene.layer_index("board");
  // Appendix B: Heisenberg on the 5 cm sweep (Table B.1), the model on 40 variable-interval frames (Table B.2).
  const bool few = few_frame_method(given_options);
  const FocalSweepPlan plan = few ? few_frame_sweep(scene, 40) : thesis_sweep(scene);
  const SweepDepthOptions options = options_for_plan(given_options, given, scene, plan);
  std::vector<TargetDistanceResult> results(distances.size());
  const auto t0 = std::chrono::steady_clock::now();
  ProgressDisplay progress("eval: checkerboard, " + std::to_string(distances.size()) + " distances: planes",
                           distances.size() * plan.size());
  const SweepDepthOptions counted = counting_planes(options, progress);
  parallel_indices(distances.size(), threads, [&](std::size_t i) {
    results[i] = run_target_at_distance(scene, board, distances[i], plan, counted, seed);
  });
  progress.finish();
  const ThesisBoardTable table = few ? ThesisBoardTable::model_b2 : ThesisBoardTable::heisenberg_b1;
  print_checkerboard_table(stdout, results, {describe(options), plan.size(), seconds_since(t0)}, table,
                           few ? "depth-of-field-stepped sweep" : "5 cm sweep");
  outputs.tables.push_back(checkerboard_csv(results, table));
  outputs.plot.board = results;
  outputs.plot.board_table = table;
}

void run_three_objects(const std::string& scenes, const SweepDepthOptions& given_options,
                       const GivenFocusOptions& given, const SweepDepthOptions& dense_options, std::uint64_t seed,
                       const SimulatorOverrides& simulator, EvalOutputs& outputs) {
  const Scene scene = load_scene(scenes, "three_objects.yaml", simulator);
  std::vector<double> distances;
  for (const auto& row : thesis_table_3_1()) distances.push_back(row.distance_m);
  if (few_frame_method(given_options)) {  // Table 3.1 as the thesis made it: Heisenberg on 200 frames, the model on 10
    const FocalSweepPlan dense_plan = thesis_sweep(scene), few_plan = few_frame_sweep(scene, 10);
    const SweepDepthOptions options = options_for_plan(given_options, given, scene, few_plan);
    SimulatedRun dense_run, few_run;
    double dense_s = 0, few_s = 0;
    ProgressDisplay progress("eval: three objects, 2 sweeps: planes", dense_plan.size() + few_plan.size());
    std::thread dense_job([&] {
      const auto t = std::chrono::steady_clock::now();
      dense_run = run_simulated_sweep(scene, dense_plan, counting_planes(dense_options, progress), seed);
      dense_s = seconds_since(t);
    });
    const auto t = std::chrono::steady_clock::now();
    few_run = run_simulated_sweep(scene, few_plan, counting_planes(options, progress), seed);
    few_s = seconds_since(t);
    dense_job.join();
    progress.finish();
    const RunInfo dense_info{describe(dense_options), dense_plan.size(), dense_s};
    const RunInfo few_info{describe(options), few_plan.size(), few_s};
    const auto dense_stats = object_stats(dense_run, distances), few_stats = object_stats(few_run, distances);
    print_model_three_objects_table(stdout, dense_stats, dense_info, few_stats, few_info);
    outputs.tables.push_back(three_objects_csv(dense_stats, dense_info, few_stats, few_info));
    outputs.plot.objects = few_stats;
    outputs.plot.objects_few_frame = true;
    return;
  }
  const FocalSweepPlan plan = thesis_sweep(scene);
  const SweepDepthOptions options = options_for_plan(given_options, given, scene, plan);
  const auto t0 = std::chrono::steady_clock::now();
  ProgressDisplay progress("eval: three objects: planes", plan.size());
  const SimulatedRun run = run_simulated_sweep(scene, plan, counting_planes(options, progress), seed);
  progress.finish();
  const RunInfo info{describe(options), plan.size(), seconds_since(t0)};
  const auto stats = object_stats(run, distances);
  print_three_objects_table(stdout, stats, run.result.grid.coverage, info);
  outputs.tables.push_back(three_objects_csv(stats, info));
  outputs.plot.objects = stats;
}

void run_hci14(const std::string& root, const SweepDepthOptions& options, const DepthThreshold& rejection,
               unsigned threads, bool leave_one_out, EvalOutputs& outputs) {
  const std::vector<std::string> dirs = hci14_scene_dirs(root);
  if (dirs.empty()) throw InputError(root + ": no HCI14 scene folders (with a sweep.yaml) in it");
  if (leave_one_out) {
    if (dirs.size() < 2) throw InputError(root + ": leave-one-out needs at least two HCI14 scene folders");
    const auto t0 = std::chrono::steady_clock::now();
    const Hci14Grid grid = run_hci14_grid(dirs, options, threads);
    print_hci14_leave_one_out(stdout, root, grid, hci14_leave_one_out(grid), seconds_since(t0));
    outputs.tables.push_back(hci14_loo_csv(grid));
    return;
  }
  std::vector<Hci14Result> results(dirs.size());
  const auto t0 = std::chrono::steady_clock::now();
  ProgressDisplay progress("eval: HCI14 scenes", dirs.size());
  parallel_indices(dirs.size(), threads, [&](std::size_t i) {
    results[i] = run_hci14_scene(dirs[i], options, rejection);
    progress.advance();
  });
  progress.finish();
  SweepDepthOptions shown = options;  // as run: full coverage, then this rejection without the end-peak rule
  shown.threshold = rejection;
  shown.reject_end_peaks = false;
  print_hci14_table(stdout, root, results, {describe(shown), 0, seconds_since(t0)});
  outputs.tables.push_back(hci14_csv(results));
}

// The real-structure scene: Heisenberg on the 5 cm sweep with the rejection (default auto) and at full coverage, the
// model on 10 frames; in parallel.
void run_structure(const SweepDepthOptions& given_options, const GivenFocusOptions& given,
                   const std::optional<DepthThreshold>& threshold, bool quick, unsigned threads, std::uint64_t seed,
                   const SimulatorOverrides& simulator) {
  StructureScene s = make_structure_scene(kStructurePhoto, kStructureDisparity, quick ? 160 : 320);
  simulator.apply(s.scene);
  if (s.scene.breathing) throw UsageError("--structure: the depth-map scene cannot render focus breathing");
  const FocalSweepPlan dense_plan = thesis_sweep(s.scene), few_plan = few_frame_sweep(s.scene, 10);
  SweepDepthOptions rejected = given_options, full = given_options, few = given_options;
  rejected.method = full.method = DepthMethod::heisenberg;
  rejected.threshold = threshold.value_or(DepthThreshold::parse("auto"));
  full.threshold = DepthThreshold{};
  few.method = DepthMethod::model;
  if (!threshold) few.threshold = DepthThreshold{};
  few = options_for_plan(few, given, s.scene, few_plan);
  const struct {
    const FocalSweepPlan& plan;
    const SweepDepthOptions& options;
  } runs[] = {{dense_plan, rejected}, {dense_plan, full}, {few_plan, few}};
  std::vector<StructureResult> rows(std::size(runs));
  parallel_indices(rows.size(), threads, [&](std::size_t i) {
    rows[i] = run_structure_scene(s, runs[i].plan, runs[i].options, seed);
    rows[i].label = describe(runs[i].options) + ", " + std::to_string(runs[i].plan.size()) + " planes";
  });
  print_structure_table(stdout,
                        describe_simulator(s.scene) + ", " + std::to_string(s.scene.image_size.width) + "x" +
                            std::to_string(s.scene.image_size.height) + " px",
                        rows);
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
  for (const char* f : {"--thesis", "--quick", "--leave-one-out", "--structure"}) specs.push_back({f, false});
  for (const char* v : {"--hci14", "--scenes", "--threads", "--hci14-threshold", "--seed", "--psf", "--optics",
                        "--breathing", "--board-distances", "--out"})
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
  const bool leave_one_out = cl.flag("--leave-one-out");
  for (const char* chosen :
       {"--measure", "--levels", "--window", "--wavelet", "--level2-weight", "--filter", "--hci14-threshold"})
    if (leave_one_out && cl.value(chosen))
      throw UsageError(std::string("--leave-one-out chooses ") + chosen + " itself; do not give it");
  const SimulatorOverrides simulator = simulator_overrides(cl);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = static_cast<unsigned>(cl.int_value("--threads", static_cast<int>(hw), 1, 64));
  const bool structure = cl.flag("--structure") || (!cl.flag("--thesis") && !cl.value("--hci14"));
  const bool thesis = cl.flag("--thesis") || (!cl.value("--hci14") && !cl.flag("--structure"));
  // HCI14 has no focus distances: only Heisenberg runs there, so a few-frame method runs the thesis part only
  // unless --hci14 asks (and then fails with the method's message).
  const bool hci14 = cl.value("--hci14") || leave_one_out ||
                     (!cl.flag("--thesis") && !cl.flag("--structure") && !few_frame_method(options));
  const std::string scenes = cl.value_or("--scenes", data_file("scenes"));
  const std::string hci14_dir = cl.value_or("--hci14", find_repository_dir("../shared/data/hci14"));

  // The sweeps run in parallel; each one single-threaded inside so that the threads do not oversubscribe.
  cv::setNumThreads(1);
  EvalOutputs outputs;
  std::optional<AtomicOutputDir> out;  // made now: a bad --out is reported before the sweeps, not after
  if (const auto dir = cl.value("--out")) out.emplace(*dir);
  if (hci14 && !fs::is_directory(hci14_dir)) {
    if (!thesis) throw InputError(hci14_dir + ": HCI14 folder not found");
    std::printf("note: HCI14 folder %s not found; the HCI14 part is skipped (give it with --hci14 DIR)\n",
                hci14_dir.c_str());
  }
  const auto seed = static_cast<std::uint64_t>(cl.int_value("--seed", static_cast<int>(kEvalSeed), 0, 1 << 30));
  if (thesis) {
    if (!fs::is_directory(scenes)) throw InputError(scenes + ": scene folder not found (give it with --scenes DIR)");
    run_checkerboard(scenes, options, given, checkerboard_distances(cl), threads, seed, simulator, outputs);
    SweepDepthOptions dense = defaults;  // the thesis's Heisenberg run, for Table 3.1 beside a few-frame method
    dense.method = DepthMethod::heisenberg;
    run_three_objects(scenes, options, given, dense, seed, simulator, outputs);
    print_eval_reliability_tables(stdout);
  }
  if (structure) {
    std::optional<DepthThreshold> threshold;
    if (cl.value("--threshold")) threshold = options.threshold;
    run_structure(options, given, threshold, cl.flag("--quick"), threads, seed, simulator);
  }
  apply_few_frame_focus_defaults(given, {}, options);  // HCI14 has no distances: no first level from them
  if (hci14 && fs::is_directory(hci14_dir))
    run_hci14(hci14_dir, options, hci14_rejection, threads, leave_one_out, outputs);
  if (out) write_eval_outputs(*out, outputs, thesis);
  std::fflush(stdout);
  return 0;
}

const RegisterCommand kRegister{
    {"eval", "accuracy vs the thesis's tables (simulated) and the HCI14 focal stacks",
     kUsage + std::string(kDepthOptionsUsage) +
         "  (--threshold applies to the thesis part, default fixed:0.05, and to the structure part, default auto)\n",
     run}};

}  // namespace
}  // namespace focusdepth
