#include "focusdepth/eval/eval_report.hpp"

#include <cmath>

#include "focusdepth/sweep_plan_options.hpp"
#include "focusdepth/eval/thesis_results.hpp"

namespace focusdepth {
namespace {

std::string pct(double fraction) {
  char b[32];
  std::snprintf(b, sizeof b, "%6.2f %%", 100.0 * fraction);
  return b;
}

std::string cm(double metres) {
  if (std::isnan(metres)) return "      -   ";
  char b[32];
  std::snprintf(b, sizeof b, "%7.2f cm", 100.0 * metres);
  return b;
}

std::string dof_text(const DepthOfField& d) {
  char b[48];
  if (std::isinf(d.far_m))
    std::snprintf(b, sizeof b, "%.0f cm - inf", 100 * d.near_m);
  else
    std::snprintf(b, sizeof b, "%.0f-%.0f cm", 100 * d.near_m, 100 * d.far_m);
  return b;
}

}  // namespace

int print_checkerboard_table(std::FILE* out, const std::vector<TargetDistanceResult>& results, const RunInfo& info,
                             ThesisBoardTable table, const std::string& sweep) {
  const bool b2 = table == ThesisBoardTable::model_b2;
  std::fprintf(out, "\nCheckerboard (thesis Appendix B, Table %s): 30 cm board, %zu-plane %s %.2f-%.2f m, %s\n",
               b2 ? "B.2, model fit" : "B.1", info.planes, sweep.c_str(), kSweepNearM, kSweepFarM, info.method.c_str());
  std::fprintf(out, "%-7s | %-17s | %-9s %-11s %-10s %-8s | %-9s %-10s %-10s %-8s | %s\n", "object", "DOF (1 px)",
               "coverage", "avg dist", "std dist", "error", "thesis:cov", "avg", "std", "error", "ours<thesis");
  int better = 0, compared = 0;
  double sum_ours = 0, sum_thesis = 0;
  for (const auto& r : results) {
    std::fprintf(out, "%4.0f cm | %-17s | %s %s %s %s |", 100 * r.distance_m, dof_text(r.depth_of_field).c_str(),
                 pct(r.stats.coverage).c_str(), cm(r.stats.mean).c_str(), cm(r.stats.stddev).c_str(),
                 pct(r.stats.error).c_str());
    const ThesisDistanceRow* t = b2 ? thesis_table_b2_at(r.distance_m) : thesis_table_b1_at(r.distance_m);
    if (!t) {
      std::fprintf(out, " %-40s |\n", "(no thesis row)");
      continue;
    }
    const bool ok = r.stats.error * 100.0 < t->error_pct;  // NaN (nothing kept) is not better
    std::fprintf(out, " %6.2f %% %7.2f cm %7.2f cm %6.2f %% | %s\n", t->coverage_pct, t->avg_cm, t->std_cm,
                 t->error_pct, ok ? "yes" : "NO");
    ++compared;
    better += ok;
    sum_ours += r.stats.error * 100.0;
    sum_thesis += t->error_pct;
  }
  if (compared)
    std::fprintf(out, "error below the thesis's at %d of %d distances; mean error %.2f %% (thesis %.2f %%); %.1f s\n",
                 better, compared, sum_ours / compared, sum_thesis / compared, info.seconds);
  return better;
}

void print_three_objects_table(std::FILE* out, const std::vector<RoiStats>& objects, double map_coverage,
                               const RunInfo& info) {
  std::fprintf(out, "\nThree objects (thesis Table 3.1): %zu-plane 5 cm sweep, %s; ROI = the object's GT pixels\n",
               info.planes, info.method.c_str());
  std::fprintf(out, "%-10s | %-9s %-12s %-10s %-8s | thesis Heisenberg (200 frames): %-8s %-10s %-10s %s\n", "",
               "Coverage", "Avg Distance", "StanDev", "Error", "Coverage", "Avg", "StanDev", "Error");
  const auto thesis = thesis_table_3_1();
  for (std::size_t i = 0; i < objects.size() && i < thesis.size(); ++i) {
    const auto& t = thesis[i];
    const auto& s = objects[i];
    std::fprintf(out, "Object %.0fm  | %s %s %s %s | %40.2f %% %7.2f cm %7.2f cm %5.2f %%\n", t.distance_m,
                 pct(s.coverage).c_str(), cm(s.mean).c_str(), cm(s.stddev).c_str(), pct(s.error).c_str(),
                 t.coverage_pct, t.avg_cm, t.std_cm, t.error_pct);
  }
  std::fprintf(out, "whole map coverage %s; %.1f s\n", pct(map_coverage).c_str(), info.seconds);
}

int print_model_three_objects_table(std::FILE* out, const std::vector<RoiStats>& dense, const RunInfo& dense_info,
                                    const std::vector<RoiStats>& few, const RunInfo& few_info) {
  std::fprintf(out, "\nThree objects (thesis Table 3.1), ROI = the object's GT pixels\n");
  std::fprintf(out, "  ours A: %zu planes, %s (%.1f s)\n  ours B: %zu planes, %s (%.1f s)\n", dense_info.planes,
               dense_info.method.c_str(), dense_info.seconds, few_info.planes, few_info.method.c_str(),
               few_info.seconds);
  std::fprintf(out, "%-10s | %-8s %-10s %-10s %-7s | %-8s %-10s %-10s %-7s | %s\n", "", "Coverage", "Avg", "StanDev",
               "Error", "Coverage", "Avg", "StanDev", "Error", "B beats thesis model?");
  const auto thesis = thesis_table_3_1();
  int beats = 0;
  for (std::size_t i = 0; i < few.size() && i < dense.size() && i < thesis.size(); ++i) {
    const auto& t = thesis[i];
    const auto row = [&](const char* name, double c, double avg_cm, double std_cm, double err, const char* tail) {
      std::fprintf(out, "%-10s | %7.2f%% %7.2f cm %7.2f cm %6.2f%% | %s\n", name, c, avg_cm, std_cm, err, tail);
    };
    char name[32];
    std::snprintf(name, sizeof name, "Object %.0fm", t.distance_m);
    const auto& a = dense[i];
    const auto& b = few[i];
    const bool ok = 100 * b.coverage >= t.lognormal_coverage_pct && 100 * b.stddev <= t.lognormal_std_cm &&
                    100 * b.error <= t.lognormal_error_pct;  // NaN compares false: nothing kept is not better
    beats += ok;
    std::fprintf(out, "%-10s | %s %s %s %s | %s %s %s %s | %s\n", name, pct(a.coverage).c_str(), cm(a.mean).c_str(),
                 cm(a.stddev).c_str(), pct(a.error).c_str(), pct(b.coverage).c_str(), cm(b.mean).c_str(),
                 cm(b.stddev).c_str(), pct(b.error).c_str(), ok ? "yes" : "NO");
    row("  thesis", t.coverage_pct, t.avg_cm, t.std_cm, t.error_pct, "thesis Heisenberg, 200 frames");
    row("  thesis", t.lognormal_coverage_pct, t.lognormal_avg_cm, t.lognormal_std_cm, t.lognormal_error_pct,
        "thesis model (LogNormal), 10 frames");
  }
  std::fprintf(out, "B at least as good as the thesis's 10-frame model on every column for %d of %zu objects\n", beats,
               few.size());
  return beats;
}

bool print_hci14_table(std::FILE* out, const std::string& root, const std::vector<Hci14Result>& results,
                       const RunInfo& info) {
  std::fprintf(out, "\nHCI14 (%s): depth in frame-index units vs gt_index.tiff at GT resolution; %s\n", root.c_str(),
               info.method.c_str());
  std::fprintf(out, "%-22s | full coverage: %-6s %-6s %-7s | with rejection: %-8s %-6s %-6s %-7s\n", "scene", "corr",
               "RMSE", "affine", "coverage", "corr", "RMSE", "affine");
  auto row = [&](const std::string& name, const Agreement& f, const Agreement* k) {
    std::fprintf(out, "%-22s |                %6.3f %6.2f %7.2f |", name.c_str(), f.correlation, f.rmse, f.affine_rmse);
    if (k)
      std::fprintf(out, "%16s %s %6.3f %6.2f %7.2f\n", "", pct(k->coverage).c_str(), k->correlation, k->rmse,
                   k->affine_rmse);
    else
      std::fprintf(out, "\n");
  };
  Agreement mean_full{0, 0, 0, 0, 0}, mean_kept{0, 0, 0, 0, 0};
  const double n = static_cast<double>(results.size());
  auto add = [&](Agreement& m, const Agreement& a) {
    m.correlation += a.correlation / n;
    m.rmse += a.rmse / n;
    m.affine_rmse += a.affine_rmse / n;
    m.coverage += a.coverage / n;
  };
  for (const auto& r : results) {
    row(r.scene, r.full, &r.thresholded);
    add(mean_full, r.full);
    add(mean_kept, r.thresholded);
  }
  row("mean", mean_full, &mean_kept);
  bool beats_all = true;
  for (const auto& p : hci14_peers()) {  // the peers' figures are at full coverage only
    Agreement a;
    a.correlation = p.correlation;
    a.rmse = p.rmse;
    a.affine_rmse = p.affine_rmse;
    row(std::string(p.name) + " (peer)", a, nullptr);
    beats_all = beats_all && mean_full.correlation > p.correlation && mean_full.rmse < p.rmse &&
                mean_full.affine_rmse < p.affine_rmse;
  }
  std::fprintf(out, "mean at full coverage %s both peers on correlation, RMSE and affine RMSE; %.1f s\n",
               beats_all ? "beats" : "does NOT beat", info.seconds);
  return beats_all;
}

}  // namespace focusdepth
