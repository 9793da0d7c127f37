#pragma once
// Renders what the camera sees of a Scene with the focus at one plane: each surface blurred by the two-lens PSF
// (eq. 3.25 and the blur floor, the scene's PSF shape: a Gaussian by default, defocus_psf.hpp), composited far to near so that nearer surfaces hide farther ones
// (their blurred edges overlap what is behind, as a real defocused occluder does), then sensor noise and 8-bit
// quantisation. Static surfaces are warped once, at construction; a moving layer is warped per frame from a texture
// pyramid; with the scene's focus breathing on, every layer is projected per frame at the active lens's image scale.
// render() is const and keeps no state, so one renderer can serve several threads.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "optics/two_lens_optics.hpp"
#include "sim/scene.hpp"

namespace focusdepth {

class SweepRenderer {
 public:
  SweepRenderer(Scene scene, TwoLensOptics optics);
  // With the scene's own optics block, or the default optics if it has none.
  explicit SweepRenderer(Scene scene);

  cv::Size image_size() const { return scene_.image_size; }
  const Scene& scene() const { return scene_; }
  const TwoLensOptics& optics() const { return optics_; }

  // One frame focused at plane_m (> 0), at scene time time_s (moving layers), noise drawn from `seed` (mixed with
  // the scene's seed). CV_8U grey; equal arguments give equal frames.
  cv::Mat render(double plane_m, std::uint64_t seed, double time_s = 0.0) const;
  // The noise-free irradiance of the same frame, CV_32F, 1.0 = a white surface.
  cv::Mat render_irradiance(double plane_m, double time_s = 0.0) const;
  // The same two with the active lens at power_dpt (what a lens reports), which may focus beyond infinity.
  cv::Mat render_at_power(double power_dpt, std::uint64_t seed, double time_s = 0.0) const;
  cv::Mat render_irradiance_at_power(double power_dpt, double time_s = 0.0) const;
  // CV_32F metres: the nearest surface's distance per pixel (where its coverage exceeds half), NaN where none. With
  // breathing, in the in-focus geometry (each surface at the scale it has when focused on), or with power_dpt in the
  // geometry of the frame at that power (the first plane's: what the depth pipeline's breathing correction outputs).
  cv::Mat ground_truth_depth(double time_s = 0.0, std::optional<double> power_dpt = std::nullopt) const;

 private:
  // A surface on a rectangle of the image plane: premultiplied irradiance and coverage (alpha) as 2 channels.
  // `rect` is in image pixels and may reach outside the image, so that out-of-frame texture blurs into it.
  struct Sprite {
    cv::Rect rect;                // the pixels stored: `content`, for layers grown by room for the widest blur
    cv::Rect content;             // where the surface is (non-zero coverage)
    cv::Mat premultiplied_alpha;  // CV_32FC2
    double distance_m = 0;
  };
  struct LayerSource {
    std::vector<cv::Mat> pyramid;  // the texture, then each level half the size
    bool moving = false;
    Sprite cached;                 // static layers only
  };

  void prepare_layers();
  void prepare_depth_slices();
  // The texture of `layer` projected at `distance_m`, on its bounding box clipped to the image grown by margin_px.
  // Without `pool` (static layers) the box is grown by margin_px too, room for the blur, in new memory; with it
  // (per-frame sprites of moving layers) the box is the surface only, in that reusable buffer.
  // `scale` multiplies the projection about the optical centre (focus breathing).
  Sprite project_layer(const SceneLayer& layer, const LayerSource& source, double distance_m, int margin_px,
                       cv::Mat* pool = nullptr, double scale = 1.0) const;
  // Every layer at time_s, in compositing order (far to near). Moving layers are built into `scratch`, with room
  // for the blur at power_dpt (none without).
  std::vector<const Sprite*> surfaces_at(double time_s, std::optional<double> power_dpt,
                                         std::vector<Sprite>& scratch) const;
  // Blurs sprite `s` by the PSF of `extent` and composites it over `out` (and its coverage over `coverage`).
  void blur_over(cv::Mat& out, cv::Mat* coverage, const Sprite& s, double extent) const;
  // What a blur is described by: the Gaussian's sigma (hypot of eq. 3.25 and the floor) for the Gaussian PSF, the
  // eq. 3.25 radius for the others (their floor is applied inside defocus_psf_blur).
  double blur_extent(double radius_px) const;
  double extent_at_power(double distance_m, double power_dpt) const;
  int margin_px(double extent) const;
  // The breathing image scale of a surface at distance_m under the active lens at power_dpt (1 without).
  double breathing_scale(double distance_m, std::optional<double> power_dpt) const;
  // The depth-map slices, far to near, each or a few neighbours together blurred for the active lens at power_dpt.
  void blur_slices_over(cv::Mat& out, double power_dpt) const;
  // The irradiance of one frame into `out` (CV_32F of image_size()), the active lens at power_dpt.
  void irradiance_into(cv::Mat& out, double power_dpt, double time_s) const;
  // The widest blur margin a surface at distance_m can need for any plane nearer than infinity.
  int max_margin_px(double distance_m) const;

  Scene scene_;
  TwoLensOptics optics_;
  std::vector<LayerSource> layers_;
  std::vector<Sprite> slices_;      // depth-map scenes, far to near
  std::vector<int> slice_pixels_;  // pixels in each slice
};

}  // namespace focusdepth
