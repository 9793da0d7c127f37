#include "focusdepth/plot_canvas.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "io/depth_colormap.hpp"  // nice_ticks

namespace focusdepth {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
// Insets of the plot area inside a panel: room for the y ticks' values and label (left), the x ticks' (bottom) and
// the title (top).
constexpr int kLeft = 70, kRight = 15, kTop = 42, kBottom = 45;

std::string tick_text(double v, double step) {
  char b[32];
  const int decimals = step >= 1 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return b;
}

void text(cv::Mat& image, const std::string& s, cv::Point at, const cv::Scalar& colour, double scale = kFontScale) {
  cv::putText(image, s, at, kFont, scale, colour, 1, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale = kFontScale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

void dashed_line(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int thickness) {
  const double length = cv::norm(b - a);
  const double dash = 8, gap = 5;
  for (double s = 0; s < length; s += dash + gap) {
    const double e = std::min(length, s + dash);
    cv::line(image, a + (b - a) * (s / length), a + (b - a) * (e / length), colour, thickness, cv::LINE_AA);
  }
}

void draw_marker(cv::Mat& image, cv::Point2d p, Marker m, const cv::Scalar& colour) {
  const int r = 4;
  const cv::Point c(cvRound(p.x), cvRound(p.y));
  switch (m) {
    case Marker::none: return;
    case Marker::circle: cv::circle(image, c, r, colour, cv::FILLED, cv::LINE_AA); return;
    case Marker::square: cv::rectangle(image, c - cv::Point(r, r), c + cv::Point(r, r), colour, cv::FILLED); return;
    case Marker::triangle: {
      const std::vector<cv::Point> t{c + cv::Point(0, -r - 2), c + cv::Point(r + 1, r), c + cv::Point(-r - 1, r)};
      cv::fillConvexPoly(image, t, colour, cv::LINE_AA);
      return;
    }
  }
}

}  // namespace

PlotRange data_range(const std::vector<double>& values, bool include_zero, double margin) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) return {0, 1};
  if (include_zero) lo = std::min(lo, 0.0);
  if (hi - lo <= 0) {
    const double half = lo == 0 ? 0.5 : std::abs(lo) * 0.1;
    return {lo - half, hi + half};
  }
  const double pad = (hi - lo) * margin;
  return {include_zero && lo == 0 ? 0.0 : lo - pad, hi + pad};
}

cv::Mat blank_plot(cv::Size size) { return cv::Mat(size, CV_8UC3, cv::Scalar(255, 255, 255)); }

PlotPanel::PlotPanel(cv::Mat& image, cv::Rect area, PlotRange x, PlotRange y)
    : image_(image),
      area_(area),
      plot_(area.x + kLeft, area.y + kTop, std::max(10, area.width - kLeft - kRight),
            std::max(10, area.height - kTop - kBottom)),
      x_(x),
      y_(y) {
  CV_Assert(image.type() == CV_8UC3 && x.hi > x.lo && y.hi > y.lo);
}

cv::Point2d PlotPanel::to_pixel(double x, double y) const {
  return {plot_.x + (x - x_.lo) / (x_.hi - x_.lo) * plot_.width,
          plot_.y + plot_.height - (y - y_.lo) / (y_.hi - y_.lo) * plot_.height};
}

void PlotPanel::draw_axes(const std::string& title, const std::string& x_label, const std::string& y_label) {
  const auto xt = nice_ticks(x_.lo, x_.hi, 8), yt = nice_ticks(y_.lo, y_.hi, 6);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : xt) {
    const cv::Point2d p = to_pixel(t, y_.lo);
    cv::line(image_, {cvRound(p.x), plot_.y}, {cvRound(p.x), plot_.y + plot_.height}, kGrid, 1);
    const std::string s = tick_text(t, xs);
    text(image_, s, {cvRound(p.x) - text_size(s).width / 2, plot_.y + plot_.height + 18}, kInk);
  }
  for (double t : yt) {
    const cv::Point2d p = to_pixel(x_.lo, t);
    cv::line(image_, {plot_.x, cvRound(p.y)}, {plot_.x + plot_.width, cvRound(p.y)}, kGrid, 1);
    const std::string s = tick_text(t, ys);
    text(image_, s, {plot_.x - 6 - text_size(s).width, cvRound(p.y) + 5}, kInk);
  }
  cv::rectangle(image_, plot_, kInk, 1);
  text(image_, title, {plot_.x, area_.y + 18}, kInk, 0.55);
  text(image_, x_label, {plot_.x + (plot_.width - text_size(x_label).width) / 2, plot_.y + plot_.height + 38}, kInk);
  // The y label above the axis's values (OpenCV draws no rotated text).
  text(image_, y_label, {area_.x + 4, plot_.y - 6}, kInk);
}

void PlotPanel::draw(const Series& s) {
  cv::Mat clip = image_(plot_);  // lines outside the plot are cut at its frame
  const cv::Point2d origin(plot_.x, plot_.y);
  std::optional<cv::Point2d> previous;
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      previous.reset();
      continue;
    }
    const cv::Point2d p = to_pixel(s.x[i], s.y[i]) - origin;
    if (s.line && previous) {
      if (s.dashed)
        dashed_line(clip, *previous, p, s.colour, 2);
      else
        cv::line(clip, *previous, p, s.colour, 2, cv::LINE_AA);
    }
    previous = p;
  }
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
      draw_marker(clip, to_pixel(s.x[i], s.y[i]) - origin, s.marker, s.colour);
}

void PlotPanel::vertical_line(double x, const cv::Scalar& colour, bool dashed, const std::string& label) {
  if (!std::isfinite(x) || x < x_.lo || x > x_.hi) return;
  const double px = to_pixel(x, y_.lo).x;
  const cv::Point2d top(px, plot_.y), bottom(px, plot_.y + plot_.height);
  if (dashed)
    dashed_line(image_, top, bottom, colour, 2);
  else
    cv::line(image_, top, bottom, colour, 2, cv::LINE_AA);
  if (label.empty()) return;
  const int w = text_size(label).width;
  const int tx = px + 4 + w < plot_.x + plot_.width ? cvRound(px) + 4 : cvRound(px) - 4 - w;  // stay inside
  text(image_, label, {tx, plot_.y - 6}, colour);  // above the frame: no legend or curve under it
}

void PlotPanel::legend(const std::vector<Series>& series) {
  int widest = 0, rows = 0;
  for (const Series& s : series)
    if (!s.name.empty()) {
      widest = std::max(widest, text_size(s.name).width);
      ++rows;
    }
  if (rows == 0) return;
  // In the corner that covers the fewest points and line samples (top right first); on a white box, as it may
  // still cover some.
  const cv::Size size(widest + 44, rows * 18 + 8);
  const auto covered = [&](const cv::Rect& box) {
    int n = 0;
    for (const Series& s : series)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        const cv::Point2d p = to_pixel(s.x[i], s.y[i]);
        n += box.contains(p);
        if (!s.line || i == 0) continue;
        const cv::Point2d q = to_pixel(s.x[i - 1], s.y[i - 1]);  // the segment to it, sampled (NaN: none drawn)
        for (double f = 0.1; f < 1; f += 0.1) n += box.contains(q + (p - q) * f);
      }
    return n;
  };
  const int left = plot_.x + 8, right = plot_.x + plot_.width - 8 - size.width;
  const int top = plot_.y + 8, bottom = plot_.y + plot_.height - 8 - size.height;
  cv::Rect box({right, top}, size);
  int least = covered(box);
  for (const cv::Point corner : {cv::Point(right, bottom), cv::Point(left, top), cv::Point(left, bottom)})
    if (const int n = covered({corner, size}); n < least) {
      least = n;
      box = {corner, size};
    }
  const int x = box.x + 6;
  cv::rectangle(image_, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image_, box, kGrid, 1);
  int y = box.y + 18;
  for (const Series& s : series) {
    if (s.name.empty()) continue;
    const cv::Point2d a(x, y - 4), b(x + 26, y - 4);
    if (s.line) {
      if (s.dashed)
        dashed_line(image_, a, b, s.colour, 2);
      else
        cv::line(image_, a, b, s.colour, 2, cv::LINE_AA);
    }
    draw_marker(image_, (a + b) * 0.5, s.marker, s.colour);
    text(image_, s.name, {x + 32, y}, kInk);
    y += 18;
  }
}

void PlotPanel::note(const std::string& s, double fx, double fy, const cv::Scalar& colour) {
  text(image_, s, {plot_.x + cvRound(fx * plot_.width), plot_.y + cvRound(fy * plot_.height)}, colour);
}

}  // namespace focusdepth
