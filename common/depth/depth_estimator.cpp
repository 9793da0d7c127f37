#include "depth/depth_estimator.hpp"

#include "config/config_error.hpp"
#include "depth/end_peaks.hpp"
#include "optics/two_lens_optics.hpp"

namespace focusdepth {

DepthEstimator::DepthEstimator(DepthMethod method, cv::Size fm_size, int num_planes,
                               const std::vector<double>& distances_m, const std::optional<OpticsParams>& optics,
                               const FocusCurveFitOptions& model, bool refine, bool reject_end_peaks, int stride,
                               cv::Size frame_size)
    : method_(method),
      impl_(make(method, fm_size, num_planes, distances_m, optics, model)),
      num_planes_(num_planes),
      distances_m_(distances_m),
      refine_(refine),
      reject_end_peaks_(reject_end_peaks),
      breathing_(optics, distances_m, fm_size, stride, frame_size) {}

DepthEstimator::Impl DepthEstimator::make(DepthMethod method, cv::Size fm_size, int n, const std::vector<double>& d,
                                          const std::optional<OpticsParams>& optics,
                                          const FocusCurveFitOptions& model) {
  if (auto why = depth_method_unusable(method, n, !d.empty(), optics.has_value())) throw InputError(*why);
  switch (method) {
    case DepthMethod::model:
      return Impl(std::in_place_type<ModelFitAccumulator>, fm_size, n, d, TwoLensOptics(*optics), model);
    case DepthMethod::gauss: return Impl(std::in_place_type<GaussAccumulator>, fm_size, n, d);
    case DepthMethod::heisenberg:
      break;
  }
  return Impl(std::in_place_type<HeisenbergAccumulator>, fm_size, n, d);
}

void DepthEstimator::add(int plane, const cv::Mat& fm, const cv::Mat& frame) {
  const cv::Mat& fm_first = breathing_.measure(plane, fm);
  const cv::Mat& frame_first = breathing_.frame(plane, frame);
  std::visit([&](auto& a) { a.add(plane, fm_first, frame_first); }, impl_);
}

void DepthEstimator::add(int plane, cv::Mat&& fm, const cv::Mat& frame) {
  auto* model = std::get_if<ModelFitAccumulator>(&impl_);
  // A breathing correction's map is its own buffer, rewritten for the next plane: copied (the const add).
  if (!model || breathing_.active()) return add(plane, static_cast<const cv::Mat&>(fm), frame);
  model->add(plane, std::move(fm), frame);
}

void DepthEstimator::release_maps(std::vector<cv::Mat>& spare) {
  if (auto* model = std::get_if<ModelFitAccumulator>(&impl_)) model->release_maps(spare);
}

DepthMap DepthEstimator::finish(const DepthThreshold& given) const {
  DepthMap map;
  const auto* h = std::get_if<HeisenbergAccumulator>(&impl_);
  const DepthThreshold t = h ? given : given.for_sigma2_only();  // only Heisenberg applies auto's peak rule
  if (h) {
    map = h->finish(t, refine_);
  } else if (const auto* m = std::get_if<ModelFitAccumulator>(&impl_)) {
    map = m->finish(t);
  } else {
    map = std::get<GaussAccumulator>(impl_).finish(t);
  }
  if (reject_end_peaks_ && t.kind != DepthThreshold::Kind::none) mark_sweep_end_peaks(map, num_planes_, distances_m_, t);
  return map;
}

const FocusCurveFitMap* DepthEstimator::model_fits() const {
  const auto* m = std::get_if<ModelFitAccumulator>(&impl_);
  return m ? &m->last_fits() : nullptr;
}

void DepthEstimator::set_threads(int threads) {
  if (auto* h = std::get_if<HeisenbergAccumulator>(&impl_)) h->set_threads(threads);
}

cv::Mat DepthEstimator::all_in_focus() const {
  return std::visit([](const auto& a) { return a.all_in_focus(); }, impl_);
}

}  // namespace focusdepth
