#pragma once
// A line chart drawn with OpenCV alone (cv::line, cv::putText): the pictures `focusdepth eval` (accuracy against
// distance) and `focusdepth depth --probe` (one pixel's focus curve) write, without a plotting dependency.
// A panel maps data coordinates into a rectangle of an 8-bit BGR image; NaN and infinite values are never drawn
// (a line breaks at them), so a run that kept no depth at some distance shows a gap, not a fake zero.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace focusdepth {

struct PlotRange {
  double lo = 0, hi = 1;
};

// The finite values' range, widened by `margin` of its span on each side (a single value: ±0.5, or ±10 %), from 0
// when include_zero. No finite value: [0, 1].
PlotRange data_range(const std::vector<double>& values, bool include_zero, double margin = 0.05);

// A white image of `size` for panels to draw on.
cv::Mat blank_plot(cv::Size size);

enum class Marker { none, circle, square, triangle };

struct Series {
  std::string name;  // in the legend; empty: not listed
  std::vector<double> x, y;
  cv::Scalar colour;
  Marker marker = Marker::none;
  bool line = true;
  bool dashed = false;
};

class PlotPanel {
 public:
  // `area`: the panel's rectangle in `image`, axes labels and ticks included (the plot area is inset for them).
  PlotPanel(cv::Mat& image, cv::Rect area, PlotRange x, PlotRange y);

  // Frame, grid, ticks and their values, the axis labels and a title above.
  void draw_axes(const std::string& title, const std::string& x_label, const std::string& y_label);
  void draw(const Series& s);
  // A vertical line at x across the plot, with a label above the plot's frame.
  void vertical_line(double x, const cv::Scalar& colour, bool dashed, const std::string& label);
  // The named series' swatches, top right inside the plot.
  void legend(const std::vector<Series>& series);
  // Text inside the plot, at a fraction (0..1) of its width and height from its top left.
  void note(const std::string& text, double fx, double fy, const cv::Scalar& colour);

  cv::Point2d to_pixel(double x, double y) const;
  const cv::Rect& plot_area() const { return plot_; }

 private:
  cv::Mat& image_;
  cv::Rect area_, plot_;
  PlotRange x_, y_;
};

}  // namespace focusdepth
