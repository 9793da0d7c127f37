#include "focus/dwt2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "config/config_error.hpp"
#include "focus/dwt2_passes.hpp"

namespace focusdepth {
namespace {

void check_image(const cv::Mat& image) {
  if (image.empty()) throw InputError("dwt2: empty image");
  if (image.channels() != 1)
    throw InputError("dwt2: image has " + std::to_string(image.channels()) + " channels, expected 1");
  if (image.depth() != CV_8U && image.depth() != CV_16U && image.depth() != CV_32F)
    throw InputError("dwt2: unsupported pixel depth " + std::to_string(image.depth()) + " (expected 8U, 16U or 32F)");
}

}  // namespace

int dwt_length(int n, Wavelet w) { return (n + filter_length(w) - 1) / 2; }
AlignedOffsets aligned_offsets(Wavelet w) {
  const WaveletFilters f = wavelet_filters(w);
  auto offset = [](std::span<const double> taps) {
    double centroid = 0;
    for (std::size_t j = 0; j < taps.size(); ++j) centroid += static_cast<double>(j) * taps[j] * taps[j];
    return static_cast<int>(std::lround((centroid - 0.5) / 2.0));
  };
  return {offset(f.dec_lo), offset(f.dec_hi)};
}
int aligned_length(int n) { return (n + 1) / 2; }

Dwt2::Dwt2(Wavelet w) : wavelet_(w) {
  const WaveletFilters f = wavelet_filters(w);
  lo_.assign(f.dec_lo.begin(), f.dec_lo.end());
  hi_.assign(f.dec_hi.begin(), f.dec_hi.end());
}

void Dwt2::compute(const cv::Mat& image, cv::Range out_rows, cv::Range out_cols, Dwt2Bands& out) {
  check_image(image);
  const int F = static_cast<int>(lo_.size());
  const int nr = out_rows.size(), nc = out_cols.size();
  if (nr <= 0 || nc <= 0 || out_rows.start < 0 || out_cols.start < 0 || out_rows.end > dwt_length(image.rows, wavelet_) ||
      out_cols.end > dwt_length(image.cols, wavelet_))
    throw InputError("dwt2: requested output window outside the transform of a " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + " image");

  const SimdPath path = active_simd_path();
  row_pass_.configure(image.cols, out_cols, lo_, hi_, path);
  const detail::Dwt2ColumnKernel column_kernel = detail::dwt2_column_kernel(F, path);

  // Rows: the column pass reads extended rows e = 0 .. 2*nr+F-3, i.e. input rows mirror(base_r + e).
  const int base_r = 2 * out_rows.start + 2 - F;
  const int ne = 2 * nr + F - 2;
  row_map_.resize(ne);
  int rmin = image.rows, rmax = -1;
  for (int e = 0; e < ne; ++e) {
    row_map_[e] = detail::mirror(base_r + e, image.rows);
    rmin = std::min(rmin, row_map_[e]);
    rmax = std::max(rmax, row_map_[e]);
  }
  for (int& r : row_map_) r -= rmin;
  row_lo_.create(rmax - rmin + 1, nc, CV_32F);
  row_hi_.create(rmax - rmin + 1, nc, CV_32F);
  for (int r = rmin; r <= rmax; ++r)
    row_pass_.filter(image.ptr(r), image.depth(), row_lo_.ptr<float>(r - rmin), row_hi_.ptr<float>(r - rmin));

  // Column pass: output row t = sum_j f[j] * extended row (2t + F - 1 - j), a weighted sum of whole rows.
  out.approx.create(nr, nc, CV_32F);
  out.horizontal.create(nr, nc, CV_32F);
  out.vertical.create(nr, nc, CV_32F);
  out.diagonal.create(nr, nc, CV_32F);
  const float* lo_rows[12];
  const float* hi_rows[12];
  for (int t = 0; t < nr; ++t) {
    for (int j = 0; j < F; ++j) {
      const int e = row_map_[2 * t + F - 1 - j];
      lo_rows[j] = row_lo_.ptr<float>(e);
      hi_rows[j] = row_hi_.ptr<float>(e);
    }
    column_kernel(lo_rows, hi_rows, lo_.data(), hi_.data(), out.approx.ptr<float>(t), out.horizontal.ptr<float>(t),
                  out.vertical.ptr<float>(t), out.diagonal.ptr<float>(t), nc);
  }
}

void Dwt2::compute_full(const cv::Mat& image, Dwt2Bands& out) {
  check_image(image);
  compute(image, cv::Range(0, dwt_length(image.rows, wavelet_)), cv::Range(0, dwt_length(image.cols, wavelet_)), out);
}

void Dwt2::compute_aligned(const cv::Mat& image, Dwt2Bands& out) {
  check_image(image);
  const AlignedOffsets off = aligned_offsets(wavelet_);
  const int first = std::min(off.low, off.high), last = std::max(off.low, off.high);
  const int rows = aligned_length(image.rows), cols = aligned_length(image.cols);
  compute(image, cv::Range(first, last + rows), cv::Range(first, last + cols), union_);
  auto cut = [&](const cv::Mat& band, int row_off, int col_off) {
    return band(cv::Rect(col_off - first, row_off - first, cols, rows));
  };
  out.approx = cut(union_.approx, off.low, off.low);
  out.horizontal = cut(union_.horizontal, off.high, off.low);  // high-pass down the columns, low-pass along rows
  out.vertical = cut(union_.vertical, off.low, off.high);
  out.diagonal = cut(union_.diagonal, off.high, off.high);
}

Dwt2Bands dwt2(const cv::Mat& image_f32, Wavelet w) {
  Dwt2 transform(w);
  Dwt2Bands bands;
  transform.compute_full(image_f32, bands);
  return bands;
}

}  // namespace focusdepth
