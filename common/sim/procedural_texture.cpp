#include "sim/procedural_texture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace focusdepth {

cv::Mat checkerboard_texture(cv::Size texels, int squares) {
  CV_Assert(texels.width > 0 && texels.height > 0 && squares > 0);
  const double square = static_cast<double>(texels.width) / squares;  // texels per square
  cv::Mat out(texels, CV_32FC1);
  for (int y = 0; y < texels.height; ++y) {
    float* row = out.ptr<float>(y);
    const long sy = static_cast<long>(std::floor((y + 0.5) / square));
    for (int x = 0; x < texels.width; ++x) {
      const long sx = static_cast<long>(std::floor((x + 0.5) / square));
      row[x] = ((sx + sy) % 2 == 0) ? 0.95f : 0.05f;
    }
  }
  return out;
}

cv::Mat value_noise_texture(cv::Size texels, double cell_texels, std::uint64_t seed) {
  CV_Assert(texels.width > 0 && texels.height > 0 && cell_texels > 0.0);
  const int gw = std::max(1, static_cast<int>(std::ceil(texels.width / cell_texels)));
  const int gh = std::max(1, static_cast<int>(std::ceil(texels.height / cell_texels)));
  cv::Mat grid(gh, gw, CV_32FC1);
  cv::RNG rng(seed == 0 ? 0x2545F4914F6CDD1DULL : seed);
  rng.fill(grid, cv::RNG::UNIFORM, 0.05, 0.95);
  if (grid.size() == texels) return grid;
  cv::Mat out;
  cv::resize(grid, out, texels, 0, 0, cv::INTER_LINEAR);
  return out;
}

cv::Mat flat_texture(cv::Size texels, double value) {
  CV_Assert(texels.width > 0 && texels.height > 0);
  return cv::Mat(texels, CV_32FC1, cv::Scalar(std::clamp(value, 0.0, 1.0)));
}

}  // namespace focusdepth
