#include "focusdepth/eval/eval_plot.hpp"

#include <algorithm>
#include <cmath>

#include "focusdepth/plot_canvas.hpp"
#include "focusdepth/eval/thesis_results.hpp"

namespace focusdepth {
namespace {

// BGR: ours blue, the thesis orange (the same colour for its board rows and its objects).
const cv::Scalar kOurs(180, 100, 30), kThesis(20, 130, 240);

struct Curves {
  std::vector<Series> error, coverage;
};

Curves board_curves(const AccuracyPlotData& d) {
  Curves c;
  if (d.board.empty()) return c;
  const bool b2 = d.board_table == ThesisBoardTable::model_b2;
  Series ours_e{"ours, board", {}, {}, kOurs, Marker::circle}, ours_c = ours_e;
  for (const auto& r : d.board) {
    ours_e.x.push_back(r.distance_m);
    ours_e.y.push_back(100 * r.stats.error);
    ours_c.x.push_back(r.distance_m);
    ours_c.y.push_back(100 * r.stats.coverage);
  }
  // The thesis's rows over the distances run (all of them between the nearest and the farthest).
  const double lo = std::min_element(d.board.begin(), d.board.end(), [](auto& a, auto& b) {
                      return a.distance_m < b.distance_m;
                    })->distance_m;
  const double hi = std::max_element(d.board.begin(), d.board.end(), [](auto& a, auto& b) {
                      return a.distance_m < b.distance_m;
                    })->distance_m;
  Series thesis_e{b2 ? "thesis B.2, board" : "thesis B.1, board", {}, {}, kThesis, Marker::square}, thesis_c = thesis_e;
  thesis_e.dashed = thesis_c.dashed = true;
  for (const auto& row : b2 ? thesis_table_b2() : thesis_table_b1()) {
    const double m = row.distance_cm / 100.0;
    if (m < lo - 1e-6 || m > hi + 1e-6) continue;
    thesis_e.x.push_back(m);
    thesis_e.y.push_back(row.error_pct);
    thesis_c.x.push_back(m);
    thesis_c.y.push_back(row.coverage_pct);
  }
  c.error = {ours_e, thesis_e};
  c.coverage = {ours_c, thesis_c};
  return c;
}

void add_object_points(const AccuracyPlotData& d, Curves& c) {
  if (d.objects.empty()) return;
  Series ours_e{"ours, objects (3.1)", {}, {}, kOurs, Marker::triangle, false}, ours_c = ours_e;
  Series thesis_e{
      d.objects_few_frame ? "thesis 3.1 model" : "thesis 3.1 Heisenberg", {}, {}, kThesis, Marker::triangle, false},
      thesis_c = thesis_e;
  const auto thesis = thesis_table_3_1();
  for (std::size_t i = 0; i < d.objects.size() && i < thesis.size(); ++i) {
    const auto& t = thesis[i];
    for (Series* s : {&ours_e, &ours_c, &thesis_e, &thesis_c}) s->x.push_back(t.distance_m);
    ours_e.y.push_back(100 * d.objects[i].error);
    ours_c.y.push_back(100 * d.objects[i].coverage);
    thesis_e.y.push_back(d.objects_few_frame ? t.lognormal_error_pct : t.error_pct);
    thesis_c.y.push_back(d.objects_few_frame ? t.lognormal_coverage_pct : t.coverage_pct);
  }
  for (Series s : {ours_e, thesis_e}) c.error.push_back(s);
  for (Series s : {ours_c, thesis_c}) c.coverage.push_back(s);
}

void values_of(const std::vector<Series>& series, std::vector<double>& x, std::vector<double>& y) {
  for (const Series& s : series) {
    x.insert(x.end(), s.x.begin(), s.x.end());
    y.insert(y.end(), s.y.begin(), s.y.end());
  }
}

void draw_panel(cv::Mat& image, cv::Rect area, PlotRange x, const std::vector<Series>& series, const char* title,
                const char* y_label) {
  std::vector<double> xs, ys;
  values_of(series, xs, ys);
  PlotPanel panel(image, area, x, data_range(ys, true, 0.08));
  panel.draw_axes(title, "distance (m)", y_label);
  for (const Series& s : series) panel.draw(s);
  panel.legend(series);
  if (series.empty()) panel.note("nothing to plot", 0.4, 0.5, cv::Scalar(0, 0, 200));
}

}  // namespace

cv::Mat draw_accuracy_plot(const AccuracyPlotData& data) {
  Curves c = board_curves(data);
  add_object_points(data, c);
  std::vector<double> xs, ys;
  values_of(c.error, xs, ys);
  const PlotRange x = data_range(xs, false, 0.04);
  cv::Mat image = blank_plot({kAccuracyPlotWidth, kAccuracyPlotHeight});
  const int half = kAccuracyPlotHeight / 2;
  draw_panel(image, {0, 0, kAccuracyPlotWidth, half}, x, c.error,
             "focusdepth eval: error |mean - truth| / truth against distance", "error (%)");
  draw_panel(image, {0, half, kAccuracyPlotWidth, kAccuracyPlotHeight - half}, x, c.coverage,
             "coverage (pixels of the target that kept a depth)", "coverage (%)");
  return image;
}

}  // namespace focusdepth
