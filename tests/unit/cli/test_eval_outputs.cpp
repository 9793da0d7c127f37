#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "config/config_error.hpp"
#include "focusdepth/eval/eval_csv.hpp"
#include "focusdepth/eval/eval_plot.hpp"
#include "focusdepth/plot_canvas.hpp"
#include "focusdepth/probe_plot.hpp"

using namespace focusdepth;

namespace {

TargetDistanceResult board_at(double distance_m, double coverage, double mean_m, double error) {
  TargetDistanceResult r;
  r.distance_m = distance_m;
  r.stats.coverage = coverage;
  r.stats.mean = mean_m;
  r.stats.stddev = 0.01;
  r.stats.error = error;
  r.depth_of_field = {distance_m - 0.1, INFINITY};
  return r;
}

// Pixels of `image` close to the BGR colour c.
int pixels_of(const cv::Mat& image, cv::Scalar c) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const auto p = image.at<cv::Vec3b>(y, x);
      n += std::abs(p[0] - c[0]) < 30 && std::abs(p[1] - c[1]) < 30 && std::abs(p[2] - c[2]) < 30;
    }
  return n;
}

}  // namespace

TEST(EvalCsv, QuotesCellsWithCommasQuotesAndNewlines) {
  CsvTable t{"t", {"a", "b"}, {}};
  t.add_row({"plain", "x, y"});
  t.add_row({"say \"hi\"", "two\nlines"});
  EXPECT_EQ(t.text(), "a,b\nplain,\"x, y\"\n\"say \"\"hi\"\"\",\"two\nlines\"\n");
}

TEST(EvalCsv, ARowOfTheWrongWidthIsABug) {
  CsvTable t{"t", {"a", "b"}, {}};
  EXPECT_THROW(t.add_row({"1"}), std::logic_error);
}

TEST(EvalCsv, NumbersAndUnknownValues) {
  EXPECT_EQ(csv_number(1.23456, 2), "1.23");
  EXPECT_EQ(csv_number(NAN, 2), "");
  EXPECT_EQ(csv_number(INFINITY, 2), "");
}

TEST(EvalCsv, CheckerboardRowsCarryOursThenTheThesisRow) {
  // 2 m: Table B.1 has 20.50 % 185.15 cm 41.79 cm 7.42 %; 2.05 m: no thesis row; 4 m: nothing kept (NaN).
  const std::vector<TargetDistanceResult> results = {board_at(2.0, 0.6149, 1.9996, 0.0002),
                                                     board_at(2.05, 0.5, 2.05, 0.0), board_at(4.0, 0.0, NAN, NAN)};
  const CsvTable t = checkerboard_csv(results, ThesisBoardTable::heisenberg_b1);
  EXPECT_EQ(t.name, "checkerboard");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"2.00", "1.900", "", "61.49", "199.96", "1.00", "0.02", "B.1", "20.50",
                                                 "185.15", "41.79", "7.42", "yes"}));
  EXPECT_EQ(t.rows[1][8], "");  // no thesis row at 2.05 m
  EXPECT_EQ(t.rows[1][12], "");
  EXPECT_EQ(t.rows[2][4], "");     // no mean: empty, not 0
  EXPECT_EQ(t.rows[2][12], "no");  // nothing kept is not below the thesis
  const CsvTable b2 = checkerboard_csv(results, ThesisBoardTable::model_b2);
  EXPECT_EQ(b2.rows[0][7], "B.2");
}

TEST(EvalCsv, ThreeObjectsOneRowPerObjectAndRun) {
  std::vector<RoiStats> dense(3), few(3);
  for (auto& s : dense) s.coverage = 0.1;
  const CsvTable heisenberg = three_objects_csv(dense, {"heisenberg", 191, 1.0});
  ASSERT_EQ(heisenberg.rows.size(), 3u);
  EXPECT_EQ(heisenberg.rows[0][0], "1.00");
  EXPECT_EQ(heisenberg.rows[0][1], "heisenberg");
  EXPECT_EQ(heisenberg.rows[0][2], "191");
  EXPECT_EQ(heisenberg.rows[0][3], "10.00");
  EXPECT_EQ(heisenberg.rows[0][7], "heisenberg_200");
  EXPECT_EQ(heisenberg.rows[0][11], "3.13");  // Table 3.1, 1 m, Heisenberg error
  const CsvTable both = three_objects_csv(dense, {"heisenberg", 191, 1.0}, few, {"model", 10, 1.0});
  ASSERT_EQ(both.rows.size(), 6u);
  EXPECT_EQ(both.rows[1][1], "model");
  EXPECT_EQ(both.rows[1][7], "lognormal_10");
}

TEST(EvalCsv, Hci14ScenesMeanAndPeers) {
  Hci14Result a, b;
  a.scene = "town";
  a.full = {10, 1.0, 0.8, 2.0, 1.0};
  a.thresholded = {5, 0.5, 0.9, 1.0, 0.5};
  b = a;
  b.scene = "kitchen";
  b.full.correlation = 0.6;
  const CsvTable t = hci14_csv({a, b});
  ASSERT_GE(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][0], "scene");
  EXPECT_EQ(t.rows[2][0], "mean");
  EXPECT_EQ(t.rows[2][2], "0.7000");
  EXPECT_EQ(t.rows.back()[0], "peer");
  EXPECT_EQ(t.rows.back()[5], "");  // peers have no figures with rejection
}

TEST(PlotCanvas, DataRangeIgnoresNonFiniteValues) {
  const PlotRange r = data_range({1.0, NAN, 3.0, INFINITY}, false, 0.0);
  EXPECT_DOUBLE_EQ(r.lo, 1.0);
  EXPECT_DOUBLE_EQ(r.hi, 3.0);
  EXPECT_DOUBLE_EQ(data_range({2.0, 4.0}, true, 0.0).lo, 0.0);
  const PlotRange none = data_range({NAN}, false);
  EXPECT_LT(none.lo, none.hi);
}

TEST(AccuracyPlot, DrawsOursAndTheThesisAtItsSize) {
  AccuracyPlotData d;
  d.board = {board_at(2.0, 0.6, 2.0, 0.001), board_at(3.0, 0.8, 3.0, 0.002), board_at(4.0, 0.9, 4.0, 0.003)};
  d.objects = std::vector<RoiStats>(3);
  const cv::Mat image = draw_accuracy_plot(d);
  EXPECT_EQ(image.size(), cv::Size(kAccuracyPlotWidth, kAccuracyPlotHeight));
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_GT(pixels_of(image, {180, 100, 30}), 500);  // ours
  EXPECT_GT(pixels_of(image, {20, 130, 240}), 500);  // the thesis's rows 2.0-4.0 m
  // Nothing to plot still gives a picture (axes and a note), never a crash.
  EXPECT_EQ(draw_accuracy_plot({}).size(), cv::Size(kAccuracyPlotWidth, kAccuracyPlotHeight));
}

TEST(Probe, PixelIsXCommaY) {
  EXPECT_EQ(parse_probe_pixel("320,240"), cv::Point(320, 240));
  for (const char* bad : {"", "12", "1,2,3", "-1,4", "a,b", "1,2x"})
    EXPECT_THROW(parse_probe_pixel(bad), InputError) << bad;
}
