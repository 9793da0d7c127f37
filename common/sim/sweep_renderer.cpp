#include "sim/sweep_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "sim/defocus_blur.hpp"
#include "sim/defocus_psf.hpp"
#include "sim/procedural_texture.hpp"
#include "sim/scratch_buffer.hpp"
#include "sim/sensor_noise.hpp"

namespace focusdepth {
namespace {

// Blur margins are planned for focal planes down to this distance (nearer planes still render, with the margin
// capped, which can only darken the outermost pixels of a very blurred surface that continues out of frame).
constexpr double kNearestPlanM = 0.2;
constexpr int kMaxMarginPx = 384;
// Procedural textures are generated at most this many texels on their long side.
constexpr double kMaxTexels = 2048.0;
// Upper bound of the automatic number of depth slices (each costs one blur per frame).
constexpr int kMaxAutoSlices = 256;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Fraction of each pixel [origin+i, origin+i+1) covered by the interval [a, b): exact anti-aliased edges.
std::vector<float> coverage(int origin, int n, double a, double b) {
  std::vector<float> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double lo = std::max<double>(origin + i, a), hi = std::min<double>(origin + i + 1, b);
    c[static_cast<std::size_t>(i)] = static_cast<float>(std::max(0.0, hi - lo));
  }
  return c;
}

std::vector<cv::Mat> build_pyramid(cv::Mat base) {
  std::vector<cv::Mat> p{std::move(base)};
  while (std::max(p.back().cols, p.back().rows) > 8) {
    cv::Mat half;
    cv::resize(p.back(), half, cv::Size(std::max(1, p.back().cols / 2), std::max(1, p.back().rows / 2)), 0, 0,
               cv::INTER_AREA);
    p.push_back(std::move(half));
  }
  return p;
}

// out = premultiplied + (1 − alpha)·out on `region` (image coordinates), from a blurred sprite whose pixel (0, 0)
// lies at `origin`; the same for the accumulated coverage if one is given.
void composite_over(cv::Mat& out, cv::Mat* coverage, const cv::Mat& blurred, cv::Point origin,
                    const cv::Rect& region) {
  for (int y = region.y; y < region.y + region.height; ++y) {
    float* o = out.ptr<float>(y);
    float* c = coverage ? coverage->ptr<float>(y) : nullptr;
    const cv::Vec2f* s = blurred.ptr<cv::Vec2f>(y - origin.y);
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec2f& pa = s[x - origin.x];
      o[x] = pa[0] + (1.0f - pa[1]) * o[x];
      if (c) c[x] = pa[1] + (1.0f - pa[1]) * c[x];
    }
  }
}

}  // namespace

SweepRenderer::SweepRenderer(Scene scene, TwoLensOptics optics) : scene_(std::move(scene)), optics_(optics) {
  if (scene_.depth_map) prepare_depth_slices();
  else prepare_layers();
}

SweepRenderer::SweepRenderer(Scene scene)
    : SweepRenderer(scene, TwoLensOptics(scene.optics.value_or(OpticsParams{}))) {}

int SweepRenderer::max_margin_px(double distance_m) const {
  const double radius = std::max(optics_.blur_radius_px(distance_m, kNearestPlanM),
                                 optics_.blur_radius_px(distance_m, std::numeric_limits<double>::infinity()));
  return std::min(margin_px(blur_extent(radius)), kMaxMarginPx);
}

double SweepRenderer::blur_extent(double radius_px) const {
  return scene_.psf.shape == PsfShape::gaussian ? std::hypot(radius_px, optics_.params().blur_floor_px) : radius_px;
}

int SweepRenderer::margin_px(double extent) const {
  return scene_.psf.shape == PsfShape::gaussian
             ? defocus_margin_px(extent)
             : defocus_psf_margin_px(scene_.psf, extent, optics_.params().blur_floor_px);
}

double SweepRenderer::extent_at_power(double distance_m, double power_dpt) const {
  return blur_extent(optics_.blur_radius_px_at_power(distance_m, power_dpt));  // eq. 3.25 (+ floor)
}

double SweepRenderer::breathing_scale(double distance_m, std::optional<double> power_dpt) const {
  if (!scene_.breathing || !power_dpt) return 1.0;
  // The chief ray's magnification at this power over the in-focus one the pinhole projection is built for; the chief
  // ray crosses the axis at the stop (OpticsParams::stop_distance_mm, else the ordinary lens at D2), where its
  // angle is −h/(o·(1 − stop·P) + stop) (focus_breathing.hpp's chief_ray_scale).
  const OpticsParams& p = optics_.params();
  const double stop = p.stop_distance_mm.value_or(p.lens_separation_mm) * 1e-3;
  const auto chief = [&](double power) { return std::abs(distance_m * (1.0 - stop * power) + stop); };
  return chief(optics_.focal_power_dpt(distance_m)) / chief(*power_dpt);
}

void SweepRenderer::prepare_layers() {
  const double f = scene_.focal_length_px();
  layers_.reserve(scene_.layers.size());
  for (const SceneLayer& layer : scene_.layers) {
    // Texels enough for the layer's closest approach, so an approaching surface never looks blurred by upsampling.
    const double near = layer.nearest_distance_m();
    const double w = layer.size_m.width * f / near, h = layer.size_m.height * f / near;
    const double scale = std::min(1.0, kMaxTexels / std::max(w, h));
    const cv::Size texels(std::max(1, static_cast<int>(std::ceil(w * scale))),
                          std::max(1, static_cast<int>(std::ceil(h * scale))));
    const LayerTexture& t = layer.texture;
    cv::Mat base;
    switch (t.kind) {
      case LayerTexture::Kind::file: base = t.image; break;
      case LayerTexture::Kind::checkerboard: base = checkerboard_texture(texels, t.squares); break;
      case LayerTexture::Kind::noise:
        // scale_px image pixels at distance_m are scale_px·distance_m/near texels at the closest approach.
        base = value_noise_texture(texels, t.scale_px * scale * layer.distance_m / near, t.seed);
        break;
      case LayerTexture::Kind::flat: base = flat_texture(cv::Size(4, 4), t.value); break;
    }
    LayerSource source;
    source.pyramid = build_pyramid(base);
    source.moving = layer.approach_speed_mps != 0.0;
    if (!source.moving && !scene_.breathing)
      source.cached = project_layer(layer, source, layer.distance_m, max_margin_px(layer.distance_m));
    layers_.push_back(std::move(source));
  }
}

SweepRenderer::Sprite SweepRenderer::project_layer(const SceneLayer& layer, const LayerSource& source,
                                                   double distance_m, int margin_px, cv::Mat* pool,
                                                   double scale) const {
  // Pinhole projection: x right, y up in metres → pixel edges at integer coordinates, the axis at the optics'
  // optical_center_px (pixel-centre coordinates: + 0.5 in edge ones), else the image centre.
  const double f = scale * scene_.focal_length_px() / distance_m;
  const double w_px = layer.size_m.width * f, h_px = layer.size_m.height * f;
  const auto& axis = optics_.params().optical_center_px;
  const double axis_u = axis ? (*axis)[0] + 0.5 : 0.5 * scene_.image_size.width;
  const double axis_v = axis ? (*axis)[1] + 0.5 : 0.5 * scene_.image_size.height;
  const double u0 = axis_u + (layer.center_m.x - 0.5 * layer.size_m.width) * f;
  const double v0 = axis_v - (layer.center_m.y + 0.5 * layer.size_m.height) * f;

  Sprite sprite;
  sprite.distance_m = distance_m;
  const cv::Rect bounds(static_cast<int>(std::floor(u0)), static_cast<int>(std::floor(v0)), 0, 0);
  const cv::Rect content(bounds.x, bounds.y, static_cast<int>(std::ceil(u0 + w_px)) - bounds.x,
                         static_cast<int>(std::ceil(v0 + h_px)) - bounds.y);
  const cv::Rect room(-margin_px, -margin_px, scene_.image_size.width + 2 * margin_px,
                      scene_.image_size.height + 2 * margin_px);
  // Static sprites store their blur room (no per-frame padding); per-frame ones store only the surface.
  const int grow = pool ? 0 : margin_px;
  const cv::Rect box =
      cv::Rect(content.x - grow, content.y - grow, content.width + 2 * grow, content.height + 2 * grow) & room;
  if (box.empty() || (content & room).empty()) return sprite;
  sprite.rect = box;
  sprite.content = content & room;

  // The smallest pyramid level still at least as fine as the projection keeps bilinear sampling alias-free enough.
  std::size_t level = 0;
  for (std::size_t k = source.pyramid.size(); k-- > 0;) {
    if (source.pyramid[k].cols >= w_px && source.pyramid[k].rows >= h_px) {
      level = k;
      break;
    }
  }
  const cv::Mat& tex = source.pyramid[level];
  const double sx = w_px / tex.cols, sy = h_px / tex.rows;
  // Texel centre (i + 0.5) lands at u0 + sx·(i + 0.5) in edge coordinates, i.e. minus 0.5 in OpenCV's centre ones.
  const cv::Matx23d to_box(sx, 0, u0 + 0.5 * sx - 0.5 - box.x, 0, sy, v0 + 0.5 * sy - 0.5 - box.y);
  thread_local cv::Mat warped_pool;
  cv::Mat warped = scratch_view(warped_pool, box.size(), CV_32FC1);
  cv::warpAffine(tex, warped, to_box, box.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);

  const auto ax = coverage(box.x, box.width, u0, u0 + w_px);
  const auto ay = coverage(box.y, box.height, v0, v0 + h_px);
  sprite.premultiplied_alpha = pool ? scratch_view(*pool, box.size(), CV_32FC2) : cv::Mat(box.size(), CV_32FC2);
  for (int y = 0; y < box.height; ++y) {
    const float* t = warped.ptr<float>(y);
    cv::Vec2f* o = sprite.premultiplied_alpha.ptr<cv::Vec2f>(y);
    for (int x = 0; x < box.width; ++x) {
      const float a = ax[static_cast<std::size_t>(x)] * ay[static_cast<std::size_t>(y)];
      o[x] = cv::Vec2f(t[x] * a, a);
    }
  }
  return sprite;
}

void SweepRenderer::prepare_depth_slices() {
  const DepthMapSurface& dm = *scene_.depth_map;
  double d_min = std::numeric_limits<double>::infinity(), d_max = 0;
  for (int y = 0; y < dm.depth.rows; ++y)
    for (int x = 0; x < dm.depth.cols; ++x) {
      const float d = dm.depth.at<float>(y, x);
      if (std::isnan(d)) continue;
      d_min = std::min<double>(d_min, d);
      d_max = std::max<double>(d_max, d);
    }
  const int margin = std::max(max_margin_px(d_min), max_margin_px(d_max));
  // The frame's edge pixels, extended outward, stand in for the scene beyond it, which blurs into the edges.
  // (Replication, not reflection: a reflected border would put every depth slice on both sides of the frame and
  // make their bounding boxes, and so memory and blur work, frame-sized.)
  cv::Mat depth, aif;
  cv::copyMakeBorder(dm.depth, depth, margin, margin, margin, margin, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(dm.all_in_focus, aif, margin, margin, margin, margin, cv::BORDER_REPLICATE);

  // Slices equal in diopters (blur is near-linear in 1/o, eq. 3.25); each renders at its pixels' mean diopter, so a
  // surface of one depth renders exactly.
  const double p_lo = 1.0 / d_max, p_hi = 1.0 / d_min;
  // Automatic: slices half as thick as the 1 px depth of field (constant in diopters, eq. 3.8), so that the blur
  // of a pixel is off by well under a pixel wherever the focus is.
  const double dof_dpt = optics_.depth_of_field_far_dpt(1.0) - optics_.depth_of_field_near_dpt(1.0);
  const int automatic = std::clamp(static_cast<int>(std::ceil((p_hi - p_lo) / (0.5 * dof_dpt))), 1, kMaxAutoSlices);
  const int n = (p_hi - p_lo) < 1e-9 ? 1 : (dm.slices > 0 ? dm.slices : automatic);
  cv::Mat index(depth.size(), CV_32SC1);
  std::vector<cv::Rect> box(static_cast<std::size_t>(n));
  std::vector<double> sum_p(static_cast<std::size_t>(n), 0.0);
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      int k = -1;
      if (!std::isnan(d)) {
        const double p = 1.0 / d;
        k = n == 1 ? 0 : std::clamp(static_cast<int>((p - p_lo) / (p_hi - p_lo) * n), 0, n - 1);
        const auto ku = static_cast<std::size_t>(k);
        box[ku] = count[ku] == 0 ? cv::Rect(x, y, 1, 1) : (box[ku] | cv::Rect(x, y, 1, 1));
        sum_p[ku] += p;
        ++count[ku];
      }
      index.at<int>(y, x) = k;
    }

  const cv::Rect padded(0, 0, depth.cols, depth.rows);
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (count[ku] == 0) continue;
    Sprite s;
    s.distance_m = count[ku] / sum_p[ku];
    // Stored tight (no blur margin): a smooth depth map has many slices as wide as the frame, and the renderer
    // pads a sprite with zeros when its blur needs room.
    const cv::Rect r = box[ku] & padded;
    s.premultiplied_alpha = cv::Mat::zeros(r.size(), CV_32FC2);
    for (int y = 0; y < r.height; ++y) {
      const int* idx = index.ptr<int>(y + r.y);
      const float* a = aif.ptr<float>(y + r.y);
      cv::Vec2f* o = s.premultiplied_alpha.ptr<cv::Vec2f>(y);
      for (int x = 0; x < r.width; ++x)
        if (idx[x + r.x] == k) o[x] = cv::Vec2f(a[x + r.x], 1.0f);
    }
    s.rect = r - cv::Point(margin, margin);
    s.content = box[ku] - cv::Point(margin, margin);
    slices_.push_back(std::move(s));
    slice_pixels_.push_back(count[ku]);
  }
  // Slice k holds diopters rising with k, so the list already runs far to near, the compositing order.
}

std::vector<const SweepRenderer::Sprite*> SweepRenderer::surfaces_at(double time_s, std::optional<double> power_dpt,
                                                                     std::vector<Sprite>& scratch) const {
  struct Entry {
    double distance;
    std::size_t order;
    const Sprite* sprite;
  };
  std::vector<Entry> entries;
  scratch.clear();
  scratch.reserve(layers_.size());
  thread_local std::vector<cv::Mat> moving_pools;
  if (moving_pools.size() < layers_.size()) moving_pools.resize(layers_.size());
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const LayerSource& src = layers_[i];
    if (!src.moving && !scene_.breathing) {
      entries.push_back({src.cached.distance_m, i, &src.cached});
      continue;
    }
    const SceneLayer& layer = scene_.layers[i];
    const double d = layer.distance_at(time_s);
    const int margin = power_dpt ? std::min(margin_px(extent_at_power(d, *power_dpt)), kMaxMarginPx) : 0;
    scratch.push_back(project_layer(layer, src, d, margin, &moving_pools[i], breathing_scale(d, power_dpt)));
    entries.push_back({d, i, &scratch.back()});
  }
  // Far to near; at equal distance the later surface is drawn later, i.e. in front.
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.distance > b.distance; });
  std::vector<const Sprite*> out;
  for (const Entry& e : entries)
    if (!e.sprite->rect.empty()) out.push_back(e.sprite);
  return out;
}

void SweepRenderer::blur_over(cv::Mat& out, cv::Mat* coverage, const Sprite& s, double extent) const {
  thread_local cv::Mat blurred_pool, padded_pool;
  const cv::Rect image(0, 0, scene_.image_size.width, scene_.image_size.height);
  const int m = margin_px(extent);
  // Only what can reach the image after blurring is blurred, and only the visible part is kept.
  const cv::Rect spread(s.content.x - m, s.content.y - m, s.content.width + 2 * m, s.content.height + 2 * m);
  const cv::Rect reach = spread & cv::Rect(-m, -m, image.width + 2 * m, image.height + 2 * m);
  const cv::Rect visible = reach & image;
  if (visible.empty()) return;
  cv::Mat source;
  if ((reach & s.rect) == reach) {
    source = s.premultiplied_alpha(reach - s.rect.tl());
  } else {  // the sprite has no stored room for this blur: zeros around it
    source = scratch_view(padded_pool, reach.size(), CV_32FC2);
    source.setTo(cv::Scalar::all(0));
    const cv::Rect stored = reach & s.rect;
    s.premultiplied_alpha(stored - s.rect.tl()).copyTo(source(stored - reach.tl()));
  }
  cv::Mat blurred = scratch_view(blurred_pool, visible.size(), CV_32FC2);
  if (scene_.psf.shape == PsfShape::gaussian) defocus_blur(source, blurred, extent, visible - reach.tl());
  else defocus_psf_blur(source, blurred, scene_.psf, extent, optics_.params().blur_floor_px, visible - reach.tl());
  composite_over(out, coverage, blurred, visible.tl(), visible);
}

void SweepRenderer::blur_slices_over(cv::Mat& out, double power_dpt) const {
  // Neighbouring slices whose blurs (Gaussian sigma, or the PSF's eq. 3.25 radius) differ by less than 0.25 px + 10 %
  // are blurred as one, at
  // their pixel-weighted mean sigma: near the focus every slice stays apart (blur differs by ~1 px a slice), far from
  // it a few merge, where a few per cent of a large sigma is invisible. Slices are disjoint, so merging is adding.
  thread_local cv::Mat group_pool, coverage_pool;
  cv::Mat coverage = scratch_view(coverage_pool, out.size(), CV_32FC1);
  coverage.setTo(cv::Scalar::all(0));
  std::vector<double> sigma(slices_.size());
  for (std::size_t k = 0; k < slices_.size(); ++k)
    sigma[k] = extent_at_power(slices_[k].distance_m, power_dpt);
  std::size_t k = 0;
  while (k < slices_.size()) {
    const double tolerance = 0.25 + 0.1 * sigma[k];
    std::size_t j = k + 1;
    while (j < slices_.size() && std::abs(sigma[j] - sigma[k]) <= tolerance) ++j;
    if (j == k + 1) {
      blur_over(out, &coverage, slices_[k], sigma[k]);
      k = j;
      continue;
    }
    Sprite group;
    double weighted = 0, weight = 0;
    for (std::size_t i = k; i < j; ++i) {
      group.content = group.content.empty() ? slices_[i].content : (group.content | slices_[i].content);
      weighted += sigma[i] * slice_pixels_[i];
      weight += slice_pixels_[i];
    }
    group.rect = group.content;
    group.premultiplied_alpha = scratch_view(group_pool, group.rect.size(), CV_32FC2);
    group.premultiplied_alpha.setTo(cv::Scalar::all(0));
    for (std::size_t i = k; i < j; ++i) {
      cv::Mat target = group.premultiplied_alpha(slices_[i].rect - group.rect.tl());
      target += slices_[i].premultiplied_alpha;
    }
    blur_over(out, &coverage, group, weighted / weight);
    k = j;
  }
  // Slices tile the surface, but each one's blurred edge is composited over the next one's separately, which
  // leaves the coverage short of 1 along their seams (dark lines). Dividing by the coverage restores the tiling;
  // where there is (almost) no surface the pixel stays dark.
  for (int y = 0; y < out.rows; ++y) {
    float* o = out.ptr<float>(y);
    const float* c = coverage.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x)
      if (c[x] > 0.05f) o[x] /= c[x];
  }
}

void SweepRenderer::irradiance_into(cv::Mat& out, double power_dpt, double time_s) const {
  if (!std::isfinite(power_dpt)) throw std::invalid_argument("SweepRenderer: focal power must be finite");
  out.setTo(cv::Scalar::all(0));
  if (scene_.depth_map) {
    blur_slices_over(out, power_dpt);
    return;
  }
  std::vector<Sprite> scratch;
  for (const Sprite* s : surfaces_at(time_s, power_dpt, scratch))
    blur_over(out, nullptr, *s, extent_at_power(s->distance_m, power_dpt));
}

cv::Mat SweepRenderer::render_irradiance_at_power(double power_dpt, double time_s) const {
  cv::Mat out(scene_.image_size, CV_32FC1);
  irradiance_into(out, power_dpt, time_s);
  return out;
}

cv::Mat SweepRenderer::render_at_power(double power_dpt, std::uint64_t seed, double time_s) const {
  thread_local cv::Mat irradiance_pool;
  cv::Mat irradiance = scratch_view(irradiance_pool, scene_.image_size, CV_32FC1);
  irradiance_into(irradiance, power_dpt, time_s);
  return apply_sensor_noise(irradiance, scene_.noise, splitmix64(scene_.seed ^ splitmix64(seed)));
}

// A plane's power by eq. 3.11 (std::invalid_argument for plane_m <= 0).
cv::Mat SweepRenderer::render_irradiance(double plane_m, double time_s) const {
  return render_irradiance_at_power(optics_.focal_power_dpt(plane_m), time_s);
}

cv::Mat SweepRenderer::render(double plane_m, std::uint64_t seed, double time_s) const {
  return render_at_power(optics_.focal_power_dpt(plane_m), seed, time_s);
}

cv::Mat SweepRenderer::ground_truth_depth(double time_s, std::optional<double> power_dpt) const {
  if (scene_.depth_map) return scene_.depth_map->depth.clone();
  const cv::Rect image(0, 0, scene_.image_size.width, scene_.image_size.height);
  cv::Mat depth(scene_.image_size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  std::vector<Sprite> scratch;
  for (const Sprite* s : surfaces_at(time_s, power_dpt, scratch)) {
    const cv::Rect visible = s->rect & image;
    for (int y = visible.y; y < visible.y + visible.height; ++y) {
      float* d = depth.ptr<float>(y);
      const cv::Vec2f* pa = s->premultiplied_alpha.ptr<cv::Vec2f>(y - s->rect.y);
      for (int x = visible.x; x < visible.x + visible.width; ++x)
        if (pa[x - s->rect.x][1] > 0.5f) d[x] = static_cast<float>(s->distance_m);
    }
  }
  return depth;
}

}  // namespace focusdepth
