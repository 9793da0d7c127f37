#include "focusdepth/eval/eval_structure.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "program/error.hpp"

namespace focusdepth {
namespace {

cv::Mat read_image(const std::string& path, int flags) {
  cv::Mat m;
  if (std::filesystem::is_regular_file(path)) m = cv::imread(path, flags);
  if (m.empty()) throw InputError(path + ": cannot read the image (is Debian's opencv-doc installed?)");
  return m;
}

// Fills the unknown (NaN) pixels from their known neighbours, growing inward, so that the renderer sees a surface
// everywhere (a hole would render as a black cut-out with a sharp edge the real scene does not have).
cv::Mat filled(cv::Mat inv_depth) {
  cv::Mat known = inv_depth == inv_depth;  // not NaN
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  for (int pass = 0; pass < 4096 && static_cast<std::size_t>(cv::countNonZero(known)) < known.total(); ++pass) {
    cv::Mat zeroed = inv_depth.clone(), sum, count;
    zeroed.setTo(0, ~known);
    cv::Mat weight;
    known.convertTo(weight, CV_32F, 1.0 / 255);
    cv::boxFilter(zeroed, sum, CV_32F, {3, 3}, {-1, -1}, false);
    cv::boxFilter(weight, count, CV_32F, {3, 3}, {-1, -1}, false);
    cv::Mat grown;
    cv::dilate(known, grown, kernel);
    for (int y = 0; y < inv_depth.rows; ++y)
      for (int x = 0; x < inv_depth.cols; ++x)
        if (!known.at<uchar>(y, x) && grown.at<uchar>(y, x))
          inv_depth.at<float>(y, x) = sum.at<float>(y, x) / count.at<float>(y, x);
    known = grown;
  }
  return inv_depth;
}

}  // namespace

StructureScene make_structure_scene(const std::string& photo, const std::string& disparity, int width, double near_m,
                                    double far_m) {
  const cv::Mat bgr = read_image(photo, cv::IMREAD_COLOR);
  const cv::Mat disp8 = read_image(disparity, cv::IMREAD_GRAYSCALE);
  if (bgr.size() != disp8.size()) throw InputError(disparity + ": size differs from " + photo);
  const cv::Size size(width, static_cast<int>(std::lround(static_cast<double>(width) * bgr.rows / bgr.cols)));
  cv::Mat grey, aif;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, grey, size, 0, 0, cv::INTER_AREA);
  grey.convertTo(aif, CV_32F, 1.0 / 255);
  // Disparity averaged over the known pixels of each output pixel: unknown (0) pixels do not pull it down.
  cv::Mat disp, known, sum, count;
  disp8.convertTo(disp, CV_32F);
  known = disp8 > 0;
  known.convertTo(known, CV_32F, 1.0 / 255);
  cv::resize(disp, sum, size, 0, 0, cv::INTER_AREA);
  cv::resize(known, count, size, 0, 0, cv::INTER_AREA);
  cv::Mat mean_disp = sum / cv::max(count, 1e-6);
  double lo = 0, hi = 0;
  cv::minMaxLoc(mean_disp, nullptr, &hi, nullptr, nullptr, count >= 0.5);
  cv::minMaxLoc(mean_disp, &lo, nullptr, nullptr, nullptr, (count >= 0.5) & (mean_disp > 0));
  if (!(hi > lo)) throw InputError(disparity + ": no range of known disparity (0 = unknown) to take depth from");
  // Inverse depth affine in disparity: hi → 1/near, lo → 1/far.
  const double slope = (1.0 / near_m - 1.0 / far_m) / (hi - lo);
  cv::Mat inv(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      inv.at<float>(y, x) = count.at<float>(y, x) >= 0.5f
                                ? static_cast<float>(1.0 / far_m + slope * (mean_disp.at<float>(y, x) - lo))
                                : std::numeric_limits<float>::quiet_NaN();
  StructureScene s;
  cv::divide(1.0, inv, s.truth);  // NaN stays NaN
  cv::Mat depth;
  cv::divide(1.0, filled(inv.clone()), depth);
  s.scene.path = photo + " + " + disparity;
  s.scene.image_size = size;
  s.scene.depth_map = DepthMapSurface{photo, disparity, aif, depth, 0};
  return s;
}

StructureResult run_structure_scene(const StructureScene& s, const FocalSweepPlan& plan,
                                    const SweepDepthOptions& options, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepDepthOptions o = options;
  o.all_in_focus = false;
  const SimulatedRun run = run_simulated_sweep(s.scene, plan, o, seed);
  std::vector<double> rel;
  std::size_t compared = 0;
  for (int y = 0; y < s.truth.rows; ++y)
    for (int x = 0; x < s.truth.cols; ++x) {
      const float t = s.truth.at<float>(y, x);
      if (std::isnan(t)) continue;
      ++compared;
      const float d = run.result.depth.at<float>(y, x);
      if (std::isfinite(d)) rel.push_back(std::abs(d - t) / t);
    }
  StructureResult r;
  r.compared = static_cast<double>(compared) / static_cast<double>(s.truth.total());
  r.coverage = compared ? static_cast<double>(rel.size()) / static_cast<double>(compared) : 0.0;
  r.mean_abs_rel = r.median_abs_rel = std::numeric_limits<double>::quiet_NaN();
  if (!rel.empty()) {
    double sum = 0;
    for (double e : rel) sum += e;
    r.mean_abs_rel = sum / static_cast<double>(rel.size());
    std::nth_element(rel.begin(), rel.begin() + static_cast<std::ptrdiff_t>(rel.size() / 2), rel.end());
    r.median_abs_rel = rel[rel.size() / 2];
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

int print_structure_table(std::FILE* out, const std::string& simulator, const std::vector<StructureResult>& rows) {
  std::fprintf(out,
               "\nReal-structure scene (Middlebury Aloe from opencv-doc: measured disparity as depth %.1f-%.1f m, its "
               "photograph as texture); %s\n",
               kStructureNearM, kStructureFarM, simulator.c_str());
  std::fprintf(out, "%-44s | %-8s | %-13s | %-15s | %s\n", "estimator", "coverage", "mean abs rel", "median abs rel",
               "target: <= 10 % at >= 70 %");
  if (!rows.empty())
    std::fprintf(out, "compared: the %.1f %% of pixels with a known disparity\n", 100 * rows[0].compared);
  int met = 0;
  for (const auto& r : rows) {
    const bool ok = r.coverage >= 0.70 && r.mean_abs_rel <= 0.10;  // NaN (nothing kept) does not meet it
    met += ok;
    std::fprintf(out, "%-44s | %6.2f %% | %11.2f %% | %13.2f %% | %s (%.1f s)\n", r.label.c_str(), 100 * r.coverage,
                 100 * r.mean_abs_rel, 100 * r.median_abs_rel, ok ? "yes" : "NO", r.seconds);
  }
  return met;
}

}  // namespace focusdepth
