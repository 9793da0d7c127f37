#pragma once
// Surface textures a scene can ask for without an image file. All are CV_32F in [0, 1] (1 = white), generated at
// the texel resolution the renderer needs, so that they stay sharp as far as the layer comes.
#include <opencv2/core.hpp>

#include <cstdint>

namespace focusdepth {

// `squares` squares across the width and as many rows as keep them square (at least one), dark 0.05 / light 0.95.
cv::Mat checkerboard_texture(cv::Size texels, int squares);

// Value noise: independent uniform values in [0.05, 0.95] on a grid of cells `cell_texels` wide, interpolated
// bilinearly, from an RNG seeded with `seed`. A cell of one texel is white noise.
cv::Mat value_noise_texture(cv::Size texels, double cell_texels, std::uint64_t seed);

// One grey level everywhere (a plain surface: no texture, no depth from focus).
cv::Mat flat_texture(cv::Size texels, double value);

}  // namespace focusdepth
