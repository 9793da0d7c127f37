#include "io/depth_colormap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace focusdepth {
namespace {

// +inf (beyond the sweep: observed free space) in a colour no colour map value takes.
const cv::Scalar kBeyondColour = cv::Scalar::all(160);

// Finite min and max of a float map; false when it has no finite value.
bool finite_range(const cv::Mat& m, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int r = 0; r < m.rows; ++r) {
    const float* p = m.ptr<float>(r);
    for (int c = 0; c < m.cols; ++c)
      if (std::isfinite(p[c])) {
        lo = std::min(lo, static_cast<double>(p[c]));
        hi = std::max(hi, static_cast<double>(p[c]));
      }
  }
  return lo <= hi;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) {
    ticks.push_back(lo);
    return ticks;
  }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

cv::Mat render_depth_colormap(const cv::Mat& depth, const DepthColormapStyle& style) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw std::invalid_argument("render_depth_colormap: need a non-empty single-channel CV_32F map");
  double lo = style.min_value, hi = style.max_value;
  double auto_lo = 0, auto_hi = 1;
  const bool any = finite_range(depth, auto_lo, auto_hi);
  if (std::isnan(lo)) lo = any ? auto_lo : 0.0;
  if (std::isnan(hi)) hi = any ? auto_hi : 1.0;
  if (!(hi > lo)) hi = lo + 1.0;

  // value → 0..255 code, reversed when near is warm (TURBO and JET run blue → red)
  auto code_of = [&](double v) {
    double t = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    if (style.near_is_warm) t = 1.0 - t;
    return static_cast<std::uint8_t>(std::lround(t * 255.0));
  };
  cv::Mat codes(depth.size(), CV_8U), unknown(depth.size(), CV_8U), beyond(depth.size(), CV_8U);
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    std::uint8_t* c = codes.ptr<std::uint8_t>(r);
    std::uint8_t* u = unknown.ptr<std::uint8_t>(r);
    std::uint8_t* b = beyond.ptr<std::uint8_t>(r);
    for (int x = 0; x < depth.cols; ++x) {
      b[x] = std::isinf(d[x]) && d[x] > 0 ? 255 : 0;
      u[x] = std::isfinite(d[x]) || b[x] ? 0 : 255;
      c[x] = std::isfinite(d[x]) ? code_of(d[x]) : 0;
    }
  }
  cv::Mat map;
  cv::applyColorMap(codes, map, style.colormap);
  map.setTo(cv::Scalar::all(0), unknown);
  map.setTo(kBeyondColour, beyond);

  // Scale bar: gradient strip, ticks, labels, unit caption; sized to read at the map's width.
  const int w = std::max(depth.cols, 160);
  const double font = std::clamp(w / 640.0 * 0.5, 0.33, 0.8);
  const int strip_h = std::max(8, static_cast<int>(w / 40));
  const int margin = static_cast<int>(12 * font / 0.5);
  const int text_h = static_cast<int>(std::ceil(22 * font / 0.5));
  const int bar_h = strip_h + 2 * text_h + 3 * 4;
  cv::Mat out(depth.rows + bar_h, w, CV_8UC3, cv::Scalar::all(255));
  map.copyTo(out(cv::Rect(0, 0, depth.cols, depth.rows)));

  const int x0 = margin, x1 = w - margin, y0 = depth.rows + 4;
  cv::Mat ramp(1, x1 - x0, CV_8U);
  for (int x = 0; x < ramp.cols; ++x) ramp.at<std::uint8_t>(0, x) = code_of(lo + (hi - lo) * x / (ramp.cols - 1.0));
  cv::Mat ramp_bgr;
  cv::applyColorMap(ramp, ramp_bgr, style.colormap);
  cv::resize(ramp_bgr, ramp_bgr, cv::Size(ramp.cols, strip_h), 0, 0, cv::INTER_NEAREST);
  ramp_bgr.copyTo(out(cv::Rect(x0, y0, ramp.cols, strip_h)));

  const std::vector<double> ticks = nice_ticks(lo, hi, std::max(4, w / 64));
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  const cv::Scalar ink(0, 0, 0);
  for (double t : ticks) {
    const int x = x0 + static_cast<int>(std::lround((t - lo) / (hi - lo) * (x1 - x0 - 1)));
    cv::line(out, {x, y0 + strip_h}, {x, y0 + strip_h + 4}, ink, 1);
    const std::string label = tick_label(t, step);
    int base = 0;
    const cv::Size ts = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
    const int tx = std::clamp(x - ts.width / 2, 0, w - ts.width);
    cv::putText(out, label, {tx, y0 + strip_h + 4 + text_h - 2}, cv::FONT_HERSHEY_SIMPLEX, font, ink, 1, cv::LINE_AA);
  }
  const std::string caption =
      style.metric ? "depth [m]   (black: unknown, grey: beyond the sweep)" : "frame index   (black: unknown)";
  int base = 0;
  const cv::Size cs = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
  cv::putText(out, caption, {std::max(0, (w - cs.width) / 2), y0 + strip_h + 4 + 2 * text_h + 2},
              cv::FONT_HERSHEY_SIMPLEX, font, ink, 1, cv::LINE_AA);
  return out;
}

}  // namespace focusdepth
