#include "calibration/target_cells.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

constexpr int kMinFrames = 5;

[[noreturn]] void fail(std::size_t sweep, const std::string& why) {
  throw InputError("calibration sweep " + std::to_string(sweep + 1) + ": " + why);
}

}  // namespace

void validate_target_sweeps(const std::vector<TargetSweep>& sweeps) {
  if (sweeps.size() < 2) {
    throw InputError("calibration: " + std::to_string(sweeps.size()) +
                     " target sweeps; β and R/d need targets at two distances at least");
  }
  for (std::size_t j = 0; j < sweeps.size(); ++j) {
    const TargetSweep& s = sweeps[j];
    if (!(s.target_distance_m > 0) || !std::isfinite(s.target_distance_m)) fail(j, "target distance is not positive");
    if (s.focus_maps.size() < static_cast<std::size_t>(kMinFrames)) {
      fail(j, std::to_string(s.focus_maps.size()) + " frames, at least " + std::to_string(kMinFrames) + " needed");
    }
    if (s.lens_power_dpt.size() != s.focus_maps.size()) {
      fail(j, std::to_string(s.lens_power_dpt.size()) + " lens powers for " + std::to_string(s.focus_maps.size()) +
                  " focus maps");
    }
    for (std::size_t k = 0; k < s.focus_maps.size(); ++k) {
      if (s.focus_maps[k].type() != CV_32FC1 || s.focus_maps[k].size() != s.focus_maps[0].size()) {
        fail(j, "frame " + std::to_string(k + 1) + ": focus map is not CV_32FC1 of the first frame's size");
      }
      if (!std::isfinite(s.lens_power_dpt[k])) fail(j, "frame " + std::to_string(k + 1) + ": lens power not finite");
    }
    if (s.target_mask.type() != CV_8UC1 || s.target_mask.size() != s.focus_maps[0].size()) {
      fail(j, "target mask is not CV_8UC1 of the focus maps' size");
    }
  }
}

std::vector<TargetCell> select_target_cells(const TargetSweep& s, std::size_t sweep, int count, int margin_cells) {
  cv::Mat inner;
  const int side = 2 * std::max(0, margin_cells) + 1;
  // Outside the frame is not target: a cell at the frame's edge has a window cut by it (and, with breathing, samples
  // the resample's replicated border), so the erosion's border is 0, not erode's default (no erosion there).
  cv::erode(s.target_mask, inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat peak = cv::Mat::zeros(s.target_mask.size(), CV_32F);
  for (const auto& m : s.focus_maps) cv::max(peak, m, peak);
  std::vector<std::pair<float, cv::Point>> ranked;
  for (int y = 0; y < inner.rows; ++y) {
    for (int x = 0; x < inner.cols; ++x) {
      if (inner.at<std::uint8_t>(y, x) && peak.at<float>(y, x) > 0) ranked.push_back({peak.at<float>(y, x), {x, y}});
    }
  }
  if (ranked.empty()) fail(sweep, "no textured cell inside the target mask");
  const std::size_t n = std::min(ranked.size(), static_cast<std::size_t>(count));
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<TargetCell> cells;
  for (std::size_t i = 0; i < n; ++i) {
    TargetCell c{sweep, ranked[i].second, {}};
    const double top = ranked[i].first;
    for (const auto& m : s.focus_maps) c.y.push_back(m.at<float>(c.at) / top);
    cells.push_back(std::move(c));
  }
  return cells;
}

}  // namespace focusdepth
