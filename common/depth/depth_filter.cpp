#include "depth/depth_filter.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why) {
  throw InputError("depth filter '" + spec + "': " + why + " (expected \"none\" or \"median:K\", K odd, " +
                   std::to_string(DepthFilter::kMinSize) + ".." + std::to_string(DepthFilter::kMaxSize) + ")");
}

// Median of the non-NaN values of the k×k window around (y, x), clamped to the grid; `votes` is scratch.
float window_median(const cv::Mat& depth, int y, int x, int half, std::vector<float>& votes) {
  votes.clear();
  for (int r = std::max(0, y - half); r <= std::min(depth.rows - 1, y + half); ++r) {
    const float* row = depth.ptr<float>(r);
    for (int c = std::max(0, x - half); c <= std::min(depth.cols - 1, x + half); ++c)
      if (!std::isnan(row[c])) votes.push_back(row[c]);
  }
  // The cell itself is a vote, so there is at least one. An even count takes the lower middle: a measured depth,
  // never a mean of two.
  const auto mid = votes.begin() + static_cast<std::ptrdiff_t>((votes.size() - 1) / 2);
  std::nth_element(votes.begin(), mid, votes.end());
  return *mid;
}

}  // namespace

DepthFilter DepthFilter::parse(const std::string& spec) {
  DepthFilter f;
  if (spec == "none") return f;
  const std::string prefix = "median:";
  if (spec.rfind(prefix, 0) != 0) bad_spec(spec, "unknown kind");
  const std::string text = spec.substr(prefix.size());
  int k = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, k);
  if (text.empty() || ec != std::errc() || ptr != end) bad_spec(spec, "size '" + text + "' is not an integer");
  if (k < kMinSize || k > kMaxSize || k % 2 == 0) bad_spec(spec, "size " + text + " is out of range or even");
  f.kind = Kind::median;
  f.size = k;
  return f;
}

std::string DepthFilter::to_string() const { return kind == Kind::none ? "none" : "median:" + std::to_string(size); }

cv::Mat filter_depth(const cv::Mat& depth, const DepthFilter& filter) {
  if (!filter.active()) return depth;
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat out(depth.size(), CV_32F);
  std::vector<float> votes;
  votes.reserve(static_cast<std::size_t>(filter.size * filter.size));
  const int half = filter.size / 2;
  for (int y = 0; y < depth.rows; ++y) {
    const float* in = depth.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) o[x] = std::isnan(in[x]) ? in[x] : window_median(depth, y, x, half, votes);
  }
  return out;
}

}  // namespace focusdepth
