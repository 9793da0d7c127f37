#pragma once
// Published figures that `focusdepth eval` prints beside its own, as data.
// Source: I. (MIT MEng thesis, 2016) in /work/shared/reference/000_67a4d073d807fdd7.txt — Appendix B Table B.1
// (Heisenberg depth uncertainty, 30 cm checkerboard, 1–8 m), Table B.2 (the same, model fit) and Table 3.1 (three objects at 1, 2, 4 m). HCI14
// peers: the project brief's measured means over the 7 HCI14 scenes at full coverage.
#include <span>

namespace focusdepth {

struct ThesisDistanceRow {
  double distance_cm, coverage_pct, avg_cm, std_cm, error_pct;
};
std::span<const ThesisDistanceRow> thesis_table_b1();  // ascending distance
const ThesisDistanceRow* thesis_table_b1_at(double distance_m);  // nullptr when the thesis has no row there
// Table B.2: the same board, model fit with the LogNormal kernel on 40 variable-interval frames.
std::span<const ThesisDistanceRow> thesis_table_b2();
const ThesisDistanceRow* thesis_table_b2_at(double distance_m);

struct ThesisObjectRow {
  double distance_m;
  double coverage_pct, avg_cm, std_cm, error_pct;                     // Heisenberg, 200 frames
  double lognormal_coverage_pct, lognormal_avg_cm, lognormal_std_cm, lognormal_error_pct;  // model fit, 10 frames
};
std::span<const ThesisObjectRow> thesis_table_3_1();

struct PeerResult {
  const char* name;
  double correlation, rmse, affine_rmse;
};
std::span<const PeerResult> hci14_peers();

}  // namespace focusdepth
