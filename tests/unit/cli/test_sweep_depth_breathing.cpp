// `focusdepth depth` / eval on a breathing sweep (focus_breathing.hpp): with the optics saying `breathing: on`, the
// frames are brought to the first plane's geometry before their focus measure, and the board's depth in that
// geometry is as good as without breathing.
#include <gtest/gtest.h>

#include "focusdepth/depth_cli_options.hpp"
#include "focusdepth/eval/eval_metrics.hpp"
#include "optics/focal_sweep_plan.hpp"
#include "sim/scene.hpp"
#include "sim/sweep_renderer.hpp"
#include "offline/sweep_depth.hpp"

using namespace focusdepth;

namespace {

// The README's optics B (+18 % image scale over the sweep), the disk PSF, the 30 cm board at 2 m.
Scene breathing_board() {
  Scene scene = Scene::load(std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/scenes/checkerboard.yaml");
  OpticsParams b;
  b.lens_separation_mm = 100.0;
  b.aperture_radius_mm = 2.5;
  b.blur_floor_px = 0.6;
  scene.optics = b;
  scene.psf.shape = PsfShape::pillbox_gaussian;
  scene.breathing = true;
  scene.set_layer_distance(scene.layer_index("board"), 2.0);
  return scene;
}

}  // namespace

TEST(SweepDepthBreathing, BoardDepthIsRightInTheFirstFramesGeometry) {
  const Scene scene = breathing_board();
  const SweepRenderer renderer(scene);
  const FocalSweepPlan plan = FocalSweepPlan::depth_of_field_stepped(renderer.optics(), 0.5, 10.0);
  std::vector<cv::Mat> frames;
  for (const auto& p : plan.planes) frames.push_back(renderer.render(p.distance_m, 1000 + p.index));
  FrameSource source;
  source.load = [&](int plane) { return frames.at(static_cast<std::size_t>(plane - 1)); };
  source.name = [](int plane) { return "plane " + std::to_string(plane); };
  const cv::Mat gt =
      renderer.ground_truth_depth(0.0, renderer.optics().focal_power_dpt(plan.planes.front().distance_m));
  const cv::Mat board = mask_where_equal(gt, 2.0, 1e-3);

  const auto run = [&](bool breathing) {
    SweepDepthOptions o;
    o.method = DepthMethod::model;
    o.optics = renderer.optics().params();
    o.optics->breathing = breathing;
    apply_few_frame_focus_defaults({}, plan.distances_m(), o);
    return estimate_sweep_depth(static_cast<int>(plan.size()), source, plan.distances_m(), o);
  };
  const SweepDepth corrected = run(true), uncorrected = run(false);
  ASSERT_TRUE(corrected.breathing_center_px);
  EXPECT_EQ(*corrected.breathing_center_px, cv::Point2d(319.5, 239.5));
  EXPECT_FALSE(uncorrected.breathing_center_px);
  const RoiStats on = roi_stats(corrected.depth, board, 2.0), off = roi_stats(uncorrected.depth, board, 2.0);
  EXPECT_GT(on.coverage, 0.5);
  EXPECT_LT(on.error, 0.01) << "corrected mean " << on.mean;
  EXPECT_GT(off.error, 0.02) << "uncorrected mean " << off.mean << ": the sweep must show the breathing";
}
