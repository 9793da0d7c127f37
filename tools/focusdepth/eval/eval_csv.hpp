#pragma once
// The tables of `focusdepth eval --out DIR` as CSV files, for a spreadsheet or a plotting script: one file per table,
// a header row, one row per distance / object / scene, ours and the published figure in columns of their own
// (thesis_* or peer), in the printed tables' units (%, cm). An unknown value (no depth kept) is an empty field.
#include <string>
#include <vector>

#include "focusdepth/eval/eval_experiments.hpp"
#include "focusdepth/eval/eval_report.hpp"

namespace focusdepth {

struct CsvTable {
  std::string name;  // the file's stem: "checkerboard" → checkerboard.csv
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // One row, as many cells as columns (else std::logic_error: a table built wrong is a bug).
  void add_row(std::vector<std::string> cells);
  // RFC 4180: comma-separated, a cell with a comma, quote or newline quoted; lines end in \n.
  std::string text() const;
};

// `value` with `decimals` decimals; "" when not finite.
std::string csv_number(double value, int decimals);

// Table B.1 / B.2: distance_m, dof_near_m, dof_far_m, coverage_pct, avg_cm, std_cm, error_pct, then the thesis's
// thesis_table (B.1|B.2), thesis_coverage_pct, thesis_avg_cm, thesis_std_cm, thesis_error_pct (empty where the
// thesis has no row) and error_below_thesis (yes|no|empty).
CsvTable checkerboard_csv(const std::vector<TargetDistanceResult>& results, ThesisBoardTable table);

// Table 3.1, one row per object and run: object_m, run (the method as run), planes, coverage_pct, avg_cm, std_cm,
// error_pct, then the thesis's column it is compared with: thesis_run (heisenberg_200|lognormal_10) and its four
// figures. `few`/`few_info` empty: the Heisenberg run only.
CsvTable three_objects_csv(const std::vector<RoiStats>& dense, const RunInfo& dense_info,
                           const std::vector<RoiStats>& few = {}, const RunInfo& few_info = {});

// HCI14: kind (scene|mean|peer), name, full coverage corr/rmse/affine_rmse, then with rejection coverage_pct,
// corr, rmse, affine_rmse (empty for the peers, whose figures are at full coverage only).
CsvTable hci14_csv(const std::vector<Hci14Result>& results);

}  // namespace focusdepth
