#include "depth/model/model_fit_accumulator.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "config/config_error.hpp"
#include "depth/end_peaks.hpp"
#include "depth/parallel_rows.hpp"
#include "depth/plane_position.hpp"

namespace focusdepth {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::vector<double> checked_distances(std::vector<double> d, int num_planes) {
  if (d.empty()) throw InputError("model fit: the sweep has no focus distances (a model fit needs them)");
  if (num_planes < FocusCurveFitter::kParameters + 1) {
    throw InputError("model fit: " + std::to_string(num_planes) + " planes, but the model has " +
                     std::to_string(FocusCurveFitter::kParameters) + " parameters and needs at least " +
                     std::to_string(FocusCurveFitter::kParameters + 1) + " planes");
  }
  return d;
}

// init with only an even sample of at most `limit` of its finite cells kept (raster order), the others NaN.
cv::Mat even_sample(const cv::Mat& init, std::size_t limit) {
  const std::size_t candidates = static_cast<std::size_t>(cv::countNonZero(init == init));  // NaN != NaN
  if (candidates <= limit) return init;
  cv::Mat out(init.size(), CV_32F, cv::Scalar(kNaN));
  std::size_t seen = 0, kept = 0;
  for (int y = 0; y < init.rows; ++y) {
    const float* i = init.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < init.cols; ++x) {
      if (!std::isfinite(i[x])) continue;
      // Keep the candidate when the running share kept falls behind limit / candidates.
      if (kept * candidates < (seen + 1) * limit) {
        o[x] = i[x];
        ++kept;
      }
      ++seen;
    }
  }
  return out;
}

// Where each cell's fit starts: Heisenberg's refined argmax in diopters; NaN (no fit) where the threshold rejects its
// σ² or, with reject_end_peaks, where its sampled maximum is an end plane.
cv::Mat fit_starts(const DepthMap& heisenberg, const DepthThreshold& threshold, bool reject_end_peaks, int last_plane) {
  cv::Mat init(heisenberg.depth.size(), CV_32F);
  for (int y = 0; y < init.rows; ++y) {
    const float* d = heisenberg.depth.ptr<float>(y);
    const float* s2 = heisenberg.sigma2.ptr<float>(y);
    const float* peak = heisenberg.peak_index.ptr<float>(y);
    float* i = init.ptr<float>(y);
    for (int x = 0; x < init.cols; ++x) {
      const bool end_peak = reject_end_peaks && is_end_peak(peak[x], last_plane);
      i[x] = threshold.accepts(s2[x], d[x]) && !end_peak ? static_cast<float>(1.0 / d[x]) : kNaN;
    }
  }
  return init;
}

// The shared width of a first, free-width pass: the median over its accepted cells, capped at the blur floor when too
// few of them measure w (FocusCurveFitOptions::cap_unmeasured_width: then the median is an upper bound). Nothing when
// no cell was accepted.
std::optional<double> shared_width_px(const FocusCurveFitMap& first, const TwoLensOptics& optics,
                                      const FocusCurveFitOptions& options) {
  std::vector<float> widths;
  std::size_t measured = 0;  // accepted fits with the three samples on the bump that measure w
  for (int y = 0; y < first.width_px.rows; ++y) {
    const float* w = first.width_px.ptr<float>(y);
    const std::uint8_t* ok = first.accepted.ptr<std::uint8_t>(y);
    const std::uint8_t* bump = first.bump_samples.ptr<std::uint8_t>(y);
    for (int x = 0; x < first.width_px.cols; ++x) {
      if (!ok[x]) continue;
      widths.push_back(w[x]);
      measured += bump[x] >= 3 ? 1 : 0;
    }
  }
  if (widths.empty()) return std::nullopt;
  std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
  double width = widths[widths.size() / 2];
  const double floor_px = optics.params().blur_floor_px;
  if (options.cap_unmeasured_width && 2 * measured < widths.size() && floor_px >= options.min_width_px)
    width = std::min(width, floor_px);
  return width;
}

// Two passes: a free-width one whose median width (shared_width_px) the second fixes for every cell. The projected
// solver's first pass fits only an even sample of the candidates (the full solver, the reference, fits them all).
FocusCurveFitMap fit_with_shared_width(const FocusCurveFitter& fitter, const TwoLensOptics& optics,
                                       const std::vector<double>& distances, const FocusCurveFitOptions& options,
                                       const std::vector<cv::Mat>& maps, const cv::Mat& init) {
  const bool projected = options.solver == FocusCurveSolver::projected;
  const std::size_t limit = projected ? static_cast<std::size_t>(options.width_sample_cells) : 0;
  FocusCurveFitMap first = fitter.fit_map(maps, limit > 0 ? even_sample(init, limit) : init);
  if (const auto width = shared_width_px(first, optics, options)) {
    FocusCurveFitOptions shared = options;
    shared.fixed_width_px = *width;
    return FocusCurveFitter(optics, distances, shared).fit_map(maps, init);
  }
  // No cell of the first pass was accepted: the free-width fits are the result (all cells of them).
  return limit > 0 ? fitter.fit_map(maps, init) : first;
}

// The accepted fits into Heisenberg's map: depth in metres (NaN where rejected), the fit's confidence, the fitted
// depth as a fractional plane index, and the coverage. On the fit's threads: a search per cell, in the finish's
// latency.
void take_fits(const FocusCurveFitMap& fits, const std::vector<double>& all_dpt, int threads, DepthMap& out) {
  std::atomic<std::size_t> known_cells{0};
  parallel_rows(out.depth.rows, std::clamp(std::min(threads, cv::getNumThreads()), 1, 64), [&](int first, int end) {
    std::size_t known = 0;
    for (int y = first; y < end; ++y) {
      const float* u = fits.inverse_distance_dpt.ptr<float>(y);
      const float* c = fits.confidence.ptr<float>(y);
      const std::uint8_t* ok = fits.accepted.ptr<std::uint8_t>(y);
      float* depth = out.depth.ptr<float>(y);
      float* conf = out.confidence.ptr<float>(y);
      float* peak = out.peak_index.ptr<float>(y);
      for (int x = 0; x < out.depth.cols; ++x) {
        if (std::isfinite(u[x])) peak[x] = static_cast<float>(fractional_plane_index(all_dpt, u[x]));
        depth[x] = ok[x] ? 1.0f / u[x] : kNaN;
        conf[x] = ok[x] ? c[x] : 0.0f;
        known += ok[x];
      }
    }
    known_cells += known;
  });
  out.coverage = static_cast<double>(known_cells.load()) / static_cast<double>(out.depth.total());
  out.metric = true;
}

}  // namespace

ModelFitAccumulator::ModelFitAccumulator(cv::Size fm_size, int num_planes, std::vector<double> focus_distance_m,
                                         const TwoLensOptics& optics, FocusCurveFitOptions options)
    : heisenberg_(fm_size, num_planes, checked_distances(focus_distance_m, num_planes)),
      distance_m_(std::move(focus_distance_m)),
      optics_(optics),
      options_(with_known_width(std::move(options))),
      fm_(static_cast<std::size_t>(num_planes)) {
  static_cast<void>(FocusCurveFitter{optics_, distance_m_, options_});  // validates the options and distances up front
}

void ModelFitAccumulator::add(int plane, const cv::Mat& fm, const cv::Mat& frame) {
  heisenberg_.add(plane, fm, frame);  // throws on a bad plane or map, before anything is kept
  fm.copyTo(fm_[static_cast<std::size_t>(plane - 1)]);
}

void ModelFitAccumulator::add(int plane, cv::Mat&& fm, const cv::Mat& frame) {
  // A buffer of its own (not a view of the caller's memory) that no other header shares: nobody can write to it.
  if (!fm.u || fm.u->refcount != 1) return add(plane, static_cast<const cv::Mat&>(fm), frame);
  heisenberg_.add(plane, fm, frame);
  fm_[static_cast<std::size_t>(plane - 1)] = std::move(fm);
}

void ModelFitAccumulator::reset() {
  heisenberg_.reset();
  for (auto& m : fm_) m.release();
}

void ModelFitAccumulator::release_maps(std::vector<cv::Mat>& spare) {
  heisenberg_.reset();
  for (auto& m : fm_) {
    if (!m.empty()) spare.push_back(std::move(m));
    m.release();
  }
}

DepthMap ModelFitAccumulator::finish(const DepthThreshold& threshold) const {
  std::vector<double> distances;
  std::vector<cv::Mat> maps;
  for (std::size_t k = 0; k < fm_.size(); ++k) {
    if (fm_[k].empty()) continue;
    distances.push_back(distance_m_[k]);
    maps.push_back(fm_[k]);
  }
  const FocusCurveFitter fitter(optics_, distances, options_);  // throws with fewer planes than it needs

  DepthMap out = heisenberg_.finish(DepthThreshold{}, true);
  const cv::Mat init = fit_starts(out, threshold, options_.reject_end_peaks, heisenberg_.num_planes());
  last_fits_ = options_.shared_width && options_.fixed_width_px <= 0
                   ? fit_with_shared_width(fitter, optics_, distances, options_, maps, init)
                   : fitter.fit_map(maps, init);
  std::vector<double> all_dpt;
  for (double d : distance_m_) all_dpt.push_back(1.0 / d);
  take_fits(last_fits_, all_dpt, options_.threads, out);
  return out;
}

}  // namespace focusdepth
