// The model method's fast paths (FocusCurveFitOptions::fast_paths: the pre-screen's count that skips the sort, two
// curves solved at once on SIMD lanes, the search without a branch per node) against the reference path on a
// rendered sweep: every map the same bit for bit, at 10 and 30 planes, both kernels.
#include <gtest/gtest.h>

#include <cstring>

#include "focusdepth/depth_cli_options.hpp"
#include "offline/sweep_depth.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sim/scene.hpp"
#include "sim/sweep_renderer.hpp"

using namespace focusdepth;

namespace {

bool same_bits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

TEST(ModelFitFastPaths, GiveTheReferenceMapsOnARenderedSweep) {
  const Scene scene = Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/three_objects.yaml");
  const SweepRenderer renderer(scene);
  for (int frames : {10, 30}) {
    const FocalSweepPlan plan = FocalSweepPlan::depth_of_field_stepped(renderer.optics(), 0.5, 10.0).subsampled(frames);
    std::vector<cv::Mat> images;
    for (const auto& p : plan.planes) images.push_back(renderer.render(p.distance_m, 1000 + p.index));
    FrameSource source;
    source.load = [&](int plane) { return images.at(static_cast<std::size_t>(plane - 1)); };
    source.name = [](int plane) { return "plane " + std::to_string(plane); };
    for (FocusCurveKernel kernel : {FocusCurveKernel::lognormal, FocusCurveKernel::normal}) {
      const auto run = [&](bool fast) {
        SweepDepthOptions o;
        o.method = DepthMethod::model;
        o.optics = renderer.optics().params();
        o.model.kernel = kernel;
        o.model.fast_paths = fast;
        apply_few_frame_focus_defaults({}, plan.distances_m(), o);
        return estimate_sweep_depth(static_cast<int>(plan.size()), source, plan.distances_m(), o);
      };
      const SweepDepth fast = run(true), reference = run(false);
      SCOPED_TRACE(std::to_string(frames) + " frames, " + focus_curve_kernel_name(kernel));
      // Cells of every kind: fitted and accepted, fitted and rejected, rejected by the pre-screen.
      const cv::Mat fitted = reference.model_fits.inverse_distance_dpt == reference.model_fits.inverse_distance_dpt;
      ASSERT_GT(cv::countNonZero(reference.model_fits.accepted), 1000);
      ASSERT_GT(cv::countNonZero(fitted) - cv::countNonZero(reference.model_fits.accepted), 100);
      ASSERT_GT(cv::countNonZero(~fitted), 1000);
      EXPECT_TRUE(same_bits(fast.depth, reference.depth));
      EXPECT_TRUE(same_bits(fast.confidence, reference.confidence));
      for (auto m : {&FocusCurveFitMap::inverse_distance_dpt, &FocusCurveFitMap::width_px, &FocusCurveFitMap::explained,
                     &FocusCurveFitMap::stderr_dpt, &FocusCurveFitMap::confidence, &FocusCurveFitMap::accepted,
                     &FocusCurveFitMap::bump_samples})
        EXPECT_TRUE(same_bits(fast.model_fits.*m, reference.model_fits.*m));
    }
  }
}
