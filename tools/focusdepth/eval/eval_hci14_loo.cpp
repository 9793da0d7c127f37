#include "focusdepth/eval/eval_hci14_loo.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <limits>

#include "focusdepth/eval/eval_experiments.hpp"
#include "offline/parallel_indices.hpp"
#include "focusdepth/eval/thesis_results.hpp"

namespace focusdepth {
namespace {

std::string vwc_name(const FocusMeasureParams& f) {
  char b[64];
  std::snprintf(b, sizeof b, "vwc L%d %s w%d l2w%g", f.levels, wavelet_name(f.wavelet).c_str(), f.window,
                f.level2_weight);
  return b;
}

// "fixed:0.2" (to_string's full precision would print 0.20000000000000001).
std::string rejection_name(const DepthThreshold& t) {
  if (t.kind != DepthThreshold::Kind::fixed) return t.to_string();
  char b[32];
  std::snprintf(b, sizeof b, "fixed:%g", t.value);
  return b;
}

// Mean of `pick` over the scenes where `in` is true.
template <class Pick>
double mean_over(const std::vector<bool>& in, Pick pick) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i]) {
      sum += pick(i);
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// The setting (among those `allowed`) and rejection the rule picks from the scenes in `training`. A setting's score
// is its mean over the training scenes of affine RMSE relative to the best any allowed setting reaches there. Why
// relative: the stacks' errors differ by 3x (antinous 4.4-7, the others 1.7-3.9), so a plain mean lets the hardest
// stack choose for all: on the grid with filters, the folds that train on antinous took Tenengrad (best there, worse
// elsewhere) and those holding it out the modified Laplacian (held-out 3.46 against 3.00 relative, hci14_loo.csv).
std::size_t choose_setting(const Hci14Grid& g, const std::vector<bool>& training, const Hci14Allowed& allowed) {
  const auto is_allowed = [&](std::size_t s) { return !allowed || allowed(g.settings[s]); };
  std::vector<double> best_on(g.scenes.size(), std::numeric_limits<double>::infinity());
  for (std::size_t s = 0; s < g.settings.size(); ++s)
    for (std::size_t i = 0; i < g.scenes.size() && is_allowed(s); ++i)
      best_on[i] = std::min(best_on[i], g.full[s][i].affine_rmse);  // std::min keeps the first on NaN
  std::size_t best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < g.settings.size(); ++s) {
    if (!is_allowed(s)) continue;
    const double e = mean_over(training, [&](std::size_t i) { return g.full[s][i].affine_rmse / best_on[i]; });
    if (e < best_score) best_score = e, best = s;  // NaN never wins
  }
  return best;
}

// The rejection for setting `best` on the scenes in `training`. When none keeps enough, the one keeping the most
// (the loosest), not the first in grid order.
std::size_t choose_rejection(const Hci14Grid& g, std::size_t best, const std::vector<bool>& training) {
  if (g.kept[best].empty()) throw std::logic_error("HCI14 grid: rejections of " + g.settings[best].name + " not run");
  std::size_t rejection = 0;
  double best_kept = std::numeric_limits<double>::infinity(), most_coverage = -1;
  bool any_enough = false;
  for (std::size_t r = 0; r < g.rejections.size(); ++r) {
    const auto& k = g.kept[best][r];
    const double coverage = mean_over(training, [&](std::size_t i) { return k[i].coverage; });
    const double e = mean_over(training, [&](std::size_t i) { return k[i].affine_rmse; });
    if (coverage >= kHci14LooMinCoverage) {
      if (!any_enough || e < best_kept) best_kept = e, rejection = r;
      any_enough = true;
    } else if (!any_enough && coverage > most_coverage) {
      most_coverage = coverage, rejection = r;
    }
  }
  return rejection;
}

std::pair<std::size_t, std::size_t> choose(const Hci14Grid& g, const std::vector<bool>& training,
                                           const Hci14Allowed& allowed) {
  const std::size_t s = choose_setting(g, training, allowed);
  return {s, choose_rejection(g, s, training)};
}

// The training sets of the table: each fold's, then all scenes (in-sample).
std::vector<std::vector<bool>> training_sets(std::size_t scenes) {
  std::vector<std::vector<bool>> out;
  for (std::size_t held = 0; held < scenes; ++held) {
    out.emplace_back(scenes, true);
    out.back()[held] = false;
  }
  out.emplace_back(scenes, true);
  return out;
}

// The restrictions the table chooses under: every setting, then each filter held fixed.
std::vector<Hci14Allowed> table_restrictions() {
  std::vector<Hci14Allowed> out{Hci14Allowed{}};
  for (const auto& filter : hci14_candidate_filters())
    out.push_back([spec = filter.to_string()](const Hci14Candidate& c) { return c.filter.to_string() == spec; });
  return out;
}

Agreement mean_agreement(const std::vector<Agreement>& v) {
  Agreement m{0, 0, 0, 0, 0};
  const double n = static_cast<double>(v.size());
  for (const auto& a : v) {
    m.coverage += a.coverage / n;
    m.correlation += a.correlation / n;
    m.rmse += a.rmse / n;
    m.affine_rmse += a.affine_rmse / n;
  }
  return m;
}

// The focus settings alone (no filter).
std::vector<Hci14Candidate> focus_settings(const FocusMeasureParams& base) {
  std::vector<Hci14Candidate> out;
  for (int levels : {1, 2})
    for (Wavelet w : {Wavelet::db2, Wavelet::db3, Wavelet::db4})
      for (int window : {8, 12, 16, 24})
        for (double weight : {0.125, 0.25, 0.5, 1.0}) {
          if (levels == 1 && weight != 0.25) continue;  // one level: no level-2 weight
          FocusMeasureParams f = base;
          f.kind = FocusMeasureKind::vwc;
          f.first_level = 1;
          f.levels = levels;
          f.wavelet = w;
          f.window = window;
          f.level2_weight = weight;
          out.push_back({vwc_name(f), f, DepthFilter{}});
        }
  for (FocusMeasureKind kind : {FocusMeasureKind::lapm, FocusMeasureKind::teng, FocusMeasureKind::glva})
    for (int window : {5, 9, 15}) {
      FocusMeasureParams f = base;
      f.kind = kind;
      f.window = window;
      out.push_back({focus_measure_kind_name(kind) + " w" + std::to_string(window), f, DepthFilter{}});
    }
  return out;
}

}  // namespace

std::vector<DepthFilter> hci14_candidate_filters() {
  std::vector<DepthFilter> out;
  for (const char* spec : {"none", "median:3", "median:5", "median:7", "median:9", "median:11"})
    out.push_back(DepthFilter::parse(spec));
  return out;
}

std::vector<Hci14Candidate> hci14_candidate_settings(const FocusMeasureParams& base) {
  std::vector<Hci14Candidate> out;
  for (const auto& focus : focus_settings(base))
    for (const auto& filter : hci14_candidate_filters())
      out.push_back({filter.active() ? focus.name + " " + filter.to_string() : focus.name, focus.focus, filter});
  return out;
}

std::vector<DepthThreshold> hci14_candidate_rejections() {
  std::vector<DepthThreshold> out;
  for (const char* spec : {"fixed:0.1", "fixed:0.2", "fixed:0.3", "fixed:0.5", "auto"})
    out.push_back(DepthThreshold::parse(spec));
  return out;
}

Hci14Grid run_hci14_grid(const std::vector<std::string>& scene_dirs, const SweepDepthOptions& options,
                         unsigned threads) {
  Hci14Grid g;
  g.settings = hci14_candidate_settings(options.focus);
  g.rejections = hci14_candidate_rejections();
  const std::vector<DepthFilter> filters = hci14_candidate_filters();
  const std::size_t n = scene_dirs.size(), per_focus = filters.size();
  g.full.assign(g.settings.size(), std::vector<Agreement>(n));
  g.kept.assign(g.settings.size(), {});
  std::vector<std::string> names(n);
  // One pass over a scene's frames per focus setting; its filters are applied to the maps of that pass. The
  // rejections only for the settings the table chooses (filtering every rejection's map of every setting would
  // cost 6x the filtering, most of the run): a second pass for those.
  parallel_indices(g.settings.size() / per_focus * n, threads, [&](std::size_t job) {
    const std::size_t first = job / n * per_focus, i = job % n;
    SweepDepthOptions o = options;
    o.focus = g.settings[first].focus;
    const std::vector<Hci14Rejections> r = run_hci14_scene_filters(scene_dirs[i], o, {}, filters);
    for (std::size_t f = 0; f < per_focus; ++f) g.full[first + f][i] = r[f].full;
    if (first == 0) names[i] = r.front().scene;
  });
  g.scenes = names;
  std::set<std::size_t> chosen;
  for (const auto& training : training_sets(n))
    for (const auto& allowed : table_restrictions()) chosen.insert(choose_setting(g, training, allowed));
  const std::vector<std::size_t> needed(chosen.begin(), chosen.end());
  for (std::size_t s : needed) g.kept[s].assign(g.rejections.size(), std::vector<Agreement>(n));
  parallel_indices(needed.size() * n, threads, [&](std::size_t job) {
    const std::size_t s = needed[job / n], i = job % n;
    SweepDepthOptions o = options;
    o.focus = g.settings[s].focus;
    const Hci14Rejections r = run_hci14_scene_filters(scene_dirs[i], o, g.rejections, {g.settings[s].filter}).front();
    for (std::size_t k = 0; k < r.kept.size(); ++k) g.kept[s][k][i] = r.kept[k];
  });
  return g;
}

std::vector<Hci14Fold> hci14_leave_one_out(const Hci14Grid& g, const Hci14Allowed& allowed) {
  std::vector<Hci14Fold> folds;
  for (std::size_t held = 0; held < g.scenes.size(); ++held) {
    std::vector<bool> training(g.scenes.size(), true);
    training[held] = false;
    const auto [s, r] = choose(g, training, allowed);
    folds.push_back({g.scenes[held], s, r, g.full[s][held], g.kept[s][r][held]});
  }
  return folds;
}

Hci14Fold hci14_in_sample(const Hci14Grid& g) {
  const auto [s, r] = choose(g, std::vector<bool>(g.scenes.size(), true), {});
  return {"all (in-sample)", s, r, mean_agreement(g.full[s]), mean_agreement(g.kept[s][r])};
}

CsvTable hci14_loo_csv(const Hci14Grid& g) {
  CsvTable t{
      "hci14_loo", {"setting", "filter", "scene", "rejection", "coverage_pct", "corr", "rmse", "affine_rmse"}, {}};
  const auto row = [&](std::size_t s, std::size_t i, const std::string& rejection, const Agreement& a) {
    t.add_row({g.settings[s].name, g.settings[s].filter.to_string(), g.scenes[i], rejection,
               csv_number(100 * a.coverage, 2), csv_number(a.correlation, 4), csv_number(a.rmse, 4),
               csv_number(a.affine_rmse, 4)});
  };
  for (std::size_t s = 0; s < g.settings.size(); ++s)
    for (std::size_t i = 0; i < g.scenes.size(); ++i) {
      row(s, i, "none", g.full[s][i]);
      for (std::size_t r = 0; r < g.kept[s].size(); ++r) row(s, i, rejection_name(g.rejections[r]), g.kept[s][r][i]);
    }
  return t;
}

void print_hci14_leave_one_out(std::FILE* out, const std::string& root, const Hci14Grid& g,
                               const std::vector<Hci14Fold>& folds, double seconds) {
  std::fprintf(out,
               "\nHCI14 leave-one-scene-out (%s): %zu focus settings x %zu rejections; each held-out stack gets the\n"
               "setting with the lowest mean affine RMSE (full coverage) relative to each stack's best on the other\n"
               "%zu, then the rejection with the lowest kept affine RMSE among those keeping >= %.0f %% there\n",
               root.c_str(), g.settings.size(), g.rejections.size(), g.scenes.size() - 1, 100 * kHci14LooMinCoverage);
  std::fprintf(out, "%-16s | %-33s | full: %-6s %-6s %-7s | %-10s | kept: %-8s %-6s %-6s %-7s\n", "held out",
               "setting (chosen)", "corr", "RMSE", "affine", "rejection", "coverage", "corr", "RMSE", "affine");
  const auto row = [&](const Hci14Fold& f) {
    std::fprintf(out, "%-16s | %-33s |       %6.3f %6.2f %7.2f | %-10s |       %6.2f %% %6.3f %6.2f %7.2f\n",
                 f.held_out.c_str(), g.settings[f.setting].name.c_str(), f.full.correlation, f.full.rmse,
                 f.full.affine_rmse, rejection_name(g.rejections[f.rejection]).c_str(), 100 * f.kept.coverage,
                 f.kept.correlation, f.kept.rmse, f.kept.affine_rmse);
  };
  std::vector<Agreement> full, kept;
  for (const auto& f : folds) {
    row(f);
    full.push_back(f.full);
    kept.push_back(f.kept);
  }
  const Agreement mf = mean_agreement(full), mk = mean_agreement(kept);
  std::fprintf(out, "%-16s | %-33s |       %6.3f %6.2f %7.2f | %-10s |       %6.2f %% %6.3f %6.2f %7.2f\n",
               "mean held-out", "", mf.correlation, mf.rmse, mf.affine_rmse, "", 100 * mk.coverage, mk.correlation,
               mk.rmse, mk.affine_rmse);
  row(hci14_in_sample(g));
  // The same folds with the post-filter held fixed (the focus setting and rejection still chosen per fold): what
  // the filter adds, and whether its size is a plateau or a spike.
  const auto restrictions = table_restrictions();
  const auto filters = hci14_candidate_filters();
  for (std::size_t f = 0; f < filters.size(); ++f) {
    std::vector<Agreement> f_full;
    for (const auto& fold : hci14_leave_one_out(g, restrictions[f + 1])) f_full.push_back(fold.full);
    const Agreement m = mean_agreement(f_full);
    std::fprintf(out, "%-16s | %-33s |       %6.3f %6.2f %7.2f |\n", "held-out, only",
                 ("--filter " + filters[f].to_string()).c_str(), m.correlation, m.rmse, m.affine_rmse);
  }
  for (const auto& p : hci14_peers())
    std::fprintf(out, "%-16s | %-33s |       %6.3f %6.2f %7.2f |\n", "peer", p.name, p.correlation, p.rmse,
                 p.affine_rmse);
  std::fprintf(
      out, "held-out mean at full coverage: correlation %.3f (target >= 0.85), affine RMSE %.2f (<= 3.40); %.1f s\n",
      mf.correlation, mf.affine_rmse, seconds);
}

}  // namespace focusdepth
