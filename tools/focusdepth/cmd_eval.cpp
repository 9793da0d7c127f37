// focusdepth eval: accuracy against the thesis's experiments (simulated) and the HCI14 focal stacks.
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "command.hpp"
#include "command_line.hpp"
#include "depth_cli_options.hpp"
#include "depth_outputs.hpp"
#include "eval_experiments.hpp"
#include "sim/scene.hpp"
#include "sweep_plan_options.hpp"
#include "thesis_results.hpp"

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
constexpr std::uint64_t kEvalSeed = 1;

const char* const kUsage =
    "usage: focusdepth eval [--thesis] [--hci14 DIR] [--quick] [options]\n"
    "Runs the accuracy experiments and prints each table beside the published figures.\n"
    "  thesis part (simulated, deploy/scenes): the 30 cm checkerboard at 1.0-8.0 m (thesis Appendix B, Table B.1:\n"
    "    every 10 cm to 6 m, then every 20 cm) and the three objects at 1, 2, 4 m (Table 3.1); 5 cm sweep 0.5-10 m,\n"
    "    VWC levels 1+2, Heisenberg rejection.\n"
    "  HCI14 part: the 7 focal stacks, correlation / RMSE / affine RMSE against gt_index.tiff at full coverage and\n"
    "    with Heisenberg rejection, beside the peers' means.\n"
    "With neither --thesis nor --hci14 both parts run (HCI14 from ../shared/data/hci14 beside the repository, skipped\n"
    "with a note when absent).\n\n"
    "options:\n"
    "  --thesis                       run the simulated thesis experiments\n"
    "  --hci14 DIR                    run HCI14 from DIR\n"
    "  --quick                        checkerboard at 1, 1.5, 2, 3, 4, 5, 6, 7, 8 m only\n"
    "  --scenes DIR                   scene folder (default: deploy/scenes of the repository)\n"
    "  --threads N                    parallel sweeps (default: hardware threads)\n"
    "  --hci14-threshold SPEC         rejection for HCI14 (default fixed:0.2; index units)\n";

// Runs fn(i) for i in [0, n) on `threads` threads; the first exception is rethrown.
template <class Fn>
void parallel_indices(std::size_t n, unsigned threads, Fn fn) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1u, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::string find_repository_dir(const std::string& relative) {
  std::vector<fs::path> roots = {fs::path(FOCUSDEPTH_SOURCE_DIR), fs::current_path()};
  for (const auto& r : roots)
    if (fs::exists(r / relative)) return (r / relative).lexically_normal().string();
  return (fs::path(FOCUSDEPTH_SOURCE_DIR) / relative).lexically_normal().string();
}

std::vector<double> checkerboard_distances(bool quick) {
  if (quick) return {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  std::vector<double> d;
  for (const auto& row : thesis_table_b1()) d.push_back(row.distance_cm / 100.0);
  return d;
}

std::string pct(double fraction) {
  char b[32];
  std::snprintf(b, sizeof b, "%6.2f %%", 100.0 * fraction);
  return b;
}
std::string cm(double metres) {
  char b[32];
  if (std::isnan(metres)) return "      -  ";
  std::snprintf(b, sizeof b, "%7.2f cm", 100.0 * metres);
  return b;
}

void run_checkerboard(const std::string& scenes, const SweepDepthOptions& options, bool quick, unsigned threads) {
  const Scene scene = Scene::load((fs::path(scenes) / "checkerboard.yaml").string());
  const std::size_t board = scene.layer_index("board");
  const TwoLensOptics optics(scene.optics.value_or(OpticsParams{}));
  const FocalSweepPlan plan = FocalSweepPlan::uniform_distance(optics, kSweepNearM, kSweepFarM, kSweepStepM);
  const std::vector<double> distances = checkerboard_distances(quick);
  std::vector<TargetDistanceResult> results(distances.size());
  const auto t0 = std::chrono::steady_clock::now();
  parallel_indices(distances.size(), threads, [&](std::size_t i) {
    results[i] = run_target_at_distance(scene, board, distances[i], plan, options, kEvalSeed);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("\nCheckerboard (thesis Appendix B, Table B.1): 30 cm board, %zu-plane 5 cm sweep %.2f-%.2f m, %s\n",
              plan.size(), kSweepNearM, kSweepFarM, describe(options).c_str());
  std::printf("%-7s | %-17s | %-9s %-11s %-10s %-8s | %-9s %-10s %-10s %-8s | %s\n", "object", "DOF (1 px)",
              "coverage", "avg dist", "std dist", "error", "thesis:cov", "avg", "std", "error", "ours<thesis");
  int better = 0, compared = 0;
  double sum_ours = 0, sum_thesis = 0;
  for (const auto& r : results) {
    const ThesisDistanceRow* t = thesis_table_b1_at(r.distance_m);
    char dof[40];
    if (std::isinf(r.depth_of_field.far_m))
      std::snprintf(dof, sizeof dof, "%.0f cm - inf", 100 * r.depth_of_field.near_m);
    else
      std::snprintf(dof, sizeof dof, "%.0f-%.0f cm", 100 * r.depth_of_field.near_m, 100 * r.depth_of_field.far_m);
    std::printf("%4.0f cm | %-17s | %s %s %s %s |", 100 * r.distance_m, dof, pct(r.stats.coverage).c_str(),
                cm(r.stats.mean).c_str(), cm(r.stats.stddev).c_str(), pct(r.stats.error).c_str());
    if (t) {
      const bool ok = r.stats.error * 100.0 < t->error_pct;
      std::printf(" %6.2f %% %7.2f cm %7.2f cm %6.2f %% | %s\n", t->coverage_pct, t->avg_cm, t->std_cm, t->error_pct,
                  ok ? "yes" : "NO");
      ++compared;
      better += ok;
      sum_ours += r.stats.error * 100.0;
      sum_thesis += t->error_pct;
    } else {
      std::printf(" %-40s |\n", "(no thesis row)");
    }
  }
  if (compared)
    std::printf("error below the thesis's at %d of %d distances; mean error %.2f %% (thesis %.2f %%); %.1f s\n",
                better, compared, sum_ours / compared, sum_thesis / compared, seconds);
}

void run_three_objects(const std::string& scenes, const SweepDepthOptions& options) {
  const Scene scene = Scene::load((fs::path(scenes) / "three_objects.yaml").string());
  const TwoLensOptics optics(scene.optics.value_or(OpticsParams{}));
  const FocalSweepPlan plan = FocalSweepPlan::uniform_distance(optics, kSweepNearM, kSweepFarM, kSweepStepM);
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedRun run = run_simulated_sweep(scene, plan, options, kEvalSeed);
  std::vector<double> distances;
  for (const auto& row : thesis_table_3_1()) distances.push_back(row.distance_m);
  const std::vector<RoiStats> stats = object_stats(run, distances);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("\nThree objects (thesis Table 3.1): %zu-plane 5 cm sweep, %s; ROI = the object's GT pixels\n",
              plan.size(), describe(options).c_str());
  std::printf("%-10s | %-9s %-12s %-10s %-8s | thesis Heisenberg (200 frames): %-8s %-10s %-10s %s\n", "", "Coverage",
              "Avg Distance", "StanDev", "Error", "Coverage", "Avg", "StanDev", "Error");
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const auto& t = thesis_table_3_1()[i];
    const auto& s = stats[i];
    std::printf("Object %.0fm  | %s %s %s %s | %40.2f %% %7.2f cm %7.2f cm %5.2f %%\n", t.distance_m,
                pct(s.coverage).c_str(), cm(s.mean).c_str(), cm(s.stddev).c_str(), pct(s.error).c_str(),
                t.coverage_pct, t.avg_cm, t.std_cm, t.error_pct);
  }
  std::printf("whole map coverage %s; %.1f s\n", pct(run.result.grid.coverage).c_str(), seconds);
}

void run_hci14(const std::string& root, const SweepDepthOptions& options, const DepthThreshold& rejection,
               unsigned threads) {
  const std::vector<std::string> dirs = hci14_scene_dirs(root);
  if (dirs.empty()) throw InputError(root + ": no HCI14 scene folders (with a sweep.yaml) in it");
  std::vector<Hci14Result> results(dirs.size());
  const auto t0 = std::chrono::steady_clock::now();
  parallel_indices(dirs.size(), threads, [&](std::size_t i) { results[i] = run_hci14_scene(dirs[i], options, rejection); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  SweepDepthOptions shown = options;
  shown.threshold = rejection;
  shown.reject_end_peaks = false;
  std::printf("\nHCI14 (%s): depth in frame-index units vs gt_index.tiff at GT resolution; %s\n", root.c_str(),
              describe(shown).c_str());
  std::printf("%-22s | full coverage: %-6s %-6s %-7s | with rejection: %-8s %-6s %-6s %-7s\n", "scene", "corr", "RMSE",
              "affine", "coverage", "corr", "RMSE", "affine");
  Agreement mean_full, mean_kept;
  mean_full.correlation = mean_full.rmse = mean_full.affine_rmse = 0;
  mean_kept.correlation = mean_kept.rmse = mean_kept.affine_rmse = 0;
  auto add = [&](Agreement& m, const Agreement& a) {
    m.correlation += a.correlation / results.size();
    m.rmse += a.rmse / results.size();
    m.affine_rmse += a.affine_rmse / results.size();
    m.coverage += a.coverage / results.size();
  };
  auto row = [](const std::string& name, const Agreement& f, const Agreement* k) {
    std::printf("%-22s |                %6.3f %6.2f %7.2f |", name.c_str(), f.correlation, f.rmse, f.affine_rmse);
    if (k)
      std::printf("%*s %s %6.3f %6.2f %7.2f\n", 16, "", pct(k->coverage).c_str(), k->correlation, k->rmse,
                  k->affine_rmse);
    else
      std::printf("\n");
  };
  for (const auto& r : results) {
    row(r.scene, r.full, &r.thresholded);
    add(mean_full, r.full);
    add(mean_kept, r.thresholded);
  }
  row("mean", mean_full, &mean_kept);
  for (const auto& p : hci14_peers()) {
    Agreement a;
    a.correlation = p.correlation;
    a.rmse = p.rmse;
    a.affine_rmse = p.affine_rmse;
    row(std::string(p.name) + " (peer)", a, nullptr);
  }
  bool beats_all = true;
  for (const auto& p : hci14_peers())
    beats_all = beats_all && mean_full.correlation > p.correlation && mean_full.rmse < p.rmse &&
                mean_full.affine_rmse < p.affine_rmse;
  std::printf("mean at full coverage %s both peers on correlation, RMSE and affine RMSE; %.1f s\n",
              beats_all ? "beats" : "does NOT beat", seconds);
}

int run(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = depth_option_specs();
  for (const char* f : {"--thesis", "--quick"}) specs.push_back({f, false});
  for (const char* v : {"--hci14", "--scenes", "--threads", "--hci14-threshold"}) specs.push_back({v, true});
  const CommandLine cl(args, specs);
  cl.expect_positional(0, "");
  SweepDepthOptions defaults;
  defaults.threshold = DepthThreshold::parse(kThesisThreshold);
  const SweepDepthOptions options = depth_options_from(cl, defaults);
  DepthThreshold hci14_rejection;
  try {
    hci14_rejection = DepthThreshold::parse(cl.value_or("--hci14-threshold", kHci14Threshold));
  } catch (const InputError& e) {
    throw UsageError(std::string("--hci14-threshold: ") + e.what());
  }
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = static_cast<unsigned>(cl.int_value("--threads", static_cast<int>(hw), 1, 64));
  const bool thesis = cl.flag("--thesis") || !cl.value("--hci14");
  const bool hci14 = cl.value("--hci14") || !cl.flag("--thesis");
  const std::string scenes = cl.value_or("--scenes", find_repository_dir("deploy/scenes"));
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
    run_checkerboard(scenes, options, cl.flag("--quick"), threads);
    run_three_objects(scenes, options);
  }
  if (hci14 && fs::is_directory(hci14_dir)) {
    SweepDepthOptions o = options;
    run_hci14(hci14_dir, o, hci14_rejection, threads);
  }
  std::fflush(stdout);
  return 0;
}

const RegisterCommand kRegister{
    {"eval", "accuracy vs the thesis's tables (simulated) and the HCI14 focal stacks",
     kUsage + std::string(kDepthOptionsUsage) + "  (--threshold applies to the thesis part; default fixed:0.05)\n", run}};

}  // namespace
}  // namespace focusdepth
