#include "focusdepth/eval/eval_csv.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "focusdepth/eval/thesis_results.hpp"

namespace focusdepth {
namespace {

std::string quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string pct(double fraction) { return csv_number(100.0 * fraction, 2); }
std::string cm(double metres) { return csv_number(100.0 * metres, 2); }

// Coverage %, average cm, standard deviation cm, error % of one region.
std::vector<std::string> roi_cells(const RoiStats& s) {
  return {pct(s.coverage), cm(s.mean), cm(s.stddev), pct(s.error)};
}

std::vector<std::string> thesis_cells(double coverage_pct, double avg_cm, double std_cm, double error_pct) {
  return {csv_number(coverage_pct, 2), csv_number(avg_cm, 2), csv_number(std_cm, 2), csv_number(error_pct, 2)};
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<std::string> agreement_cells(const Agreement& a) {
  return {csv_number(a.correlation, 4), csv_number(a.rmse, 3), csv_number(a.affine_rmse, 3)};
}

}  // namespace

void CsvTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns.size())
    throw std::logic_error(name + ".csv: a row of " + std::to_string(cells.size()) + " cells for " +
                           std::to_string(columns.size()) + " columns");
  rows.push_back(std::move(cells));
}

std::string CsvTable::text() const {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) out += ',';
      out += quoted(cells[i]);
    }
    out += '\n';
  };
  line(columns);
  for (const auto& r : rows) line(r);
  return out;
}

std::string csv_number(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, value);
  return b;
}

CsvTable checkerboard_csv(const std::vector<TargetDistanceResult>& results, ThesisBoardTable table) {
  const bool b2 = table == ThesisBoardTable::model_b2;
  CsvTable t{"checkerboard",
             {"distance_m", "dof_near_m", "dof_far_m", "coverage_pct", "avg_cm", "std_cm", "error_pct", "thesis_table",
              "thesis_coverage_pct", "thesis_avg_cm", "thesis_std_cm", "thesis_error_pct", "error_below_thesis"},
             {}};
  for (const auto& r : results) {
    const ThesisDistanceRow* row = b2 ? thesis_table_b2_at(r.distance_m) : thesis_table_b1_at(r.distance_m);
    std::vector<std::string> cells = {csv_number(r.distance_m, 2), csv_number(r.depth_of_field.near_m, 3),
                                      csv_number(r.depth_of_field.far_m, 3)};  // far inf: empty
    cells = joined(cells, roi_cells(r.stats));
    cells.push_back(b2 ? "B.2" : "B.1");
    if (row) {
      cells = joined(cells, thesis_cells(row->coverage_pct, row->avg_cm, row->std_cm, row->error_pct));
      cells.push_back(r.stats.error * 100.0 < row->error_pct ? "yes" : "no");  // NaN (nothing kept) is not below
    } else {
      cells.insert(cells.end(), 5, "");
    }
    t.add_row(std::move(cells));
  }
  return t;
}

CsvTable three_objects_csv(const std::vector<RoiStats>& dense, const RunInfo& dense_info,
                           const std::vector<RoiStats>& few, const RunInfo& few_info) {
  CsvTable t{"three_objects",
             {"object_m", "run", "planes", "coverage_pct", "avg_cm", "std_cm", "error_pct", "thesis_run",
              "thesis_coverage_pct", "thesis_avg_cm", "thesis_std_cm", "thesis_error_pct"},
             {}};
  const auto thesis = thesis_table_3_1();
  for (std::size_t i = 0; i < thesis.size(); ++i) {
    const auto& o = thesis[i];
    const auto row = [&](const RoiStats& s, const RunInfo& info, const std::vector<std::string>& compared) {
      t.add_row(joined(joined({csv_number(o.distance_m, 2), info.method, std::to_string(info.planes)}, roi_cells(s)),
                       compared));
    };
    if (i < dense.size())
      row(dense[i], dense_info,
          joined({"heisenberg_200"}, thesis_cells(o.coverage_pct, o.avg_cm, o.std_cm, o.error_pct)));
    if (i < few.size())
      row(few[i], few_info,
          joined({"lognormal_10"}, thesis_cells(o.lognormal_coverage_pct, o.lognormal_avg_cm, o.lognormal_std_cm,
                                                o.lognormal_error_pct)));
  }
  return t;
}

CsvTable hci14_csv(const std::vector<Hci14Result>& results) {
  CsvTable t{"hci14",
             {"kind", "name", "corr", "rmse", "affine_rmse", "rejection_coverage_pct", "rejection_corr",
              "rejection_rmse", "rejection_affine_rmse"},
             {}};
  Agreement mean_full{0, 0, 0, 0, 0}, mean_kept{0, 0, 0, 0, 0};
  const double n = static_cast<double>(results.size());
  const auto add = [&](Agreement& m, const Agreement& a) {
    m.coverage += a.coverage / n;
    m.correlation += a.correlation / n;
    m.rmse += a.rmse / n;
    m.affine_rmse += a.affine_rmse / n;
  };
  const auto row = [&](const char* kind, const std::string& name, const Agreement& full, const Agreement& kept) {
    t.add_row(joined(joined({kind, name}, agreement_cells(full)), joined({pct(kept.coverage)}, agreement_cells(kept))));
  };
  for (const auto& r : results) {
    row("scene", r.scene, r.full, r.thresholded);
    add(mean_full, r.full);
    add(mean_kept, r.thresholded);
  }
  if (!results.empty()) row("mean", "mean", mean_full, mean_kept);
  for (const auto& p : hci14_peers()) {
    Agreement a;
    a.correlation = p.correlation;
    a.rmse = p.rmse;
    a.affine_rmse = p.affine_rmse;
    t.add_row(joined(joined({"peer", p.name}, agreement_cells(a)), {"", "", "", ""}));
  }
  return t;
}

}  // namespace focusdepth
