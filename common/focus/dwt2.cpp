#include "focus/dwt2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// pywt's 'symmetric' extension: the signal mirrored about its half-sample ends, repeated with period 2n (so a filter
// longer than the signal still finds a value; pywt does the same).
int mirror(int i, int n) {
  const int period = 2 * n;
  int m = i % period;
  if (m < 0) m += period;
  return m >= n ? period - 1 - m : m;
}

template <class T>
void split_row(const T* src, const std::vector<int>& map, int interior_begin, int interior_end, int base, float* even,
               float* odd, int count) {
  for (int m = 0; m < interior_begin; ++m) {
    even[m] = static_cast<float>(src[map[2 * m]]);
    odd[m] = static_cast<float>(src[map[2 * m + 1]]);
  }
  const T* s = src + base;
  for (int m = interior_begin; m < interior_end; ++m) {
    even[m] = static_cast<float>(s[2 * m]);
    odd[m] = static_cast<float>(s[2 * m + 1]);
  }
  for (int m = interior_end; m < count; ++m) {
    even[m] = static_cast<float>(src[map[2 * m]]);
    odd[m] = static_cast<float>(src[map[2 * m + 1]]);
  }
}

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
  const int h = F / 2;
  const int nr = out_rows.size(), nc = out_cols.size();
  if (nr <= 0 || nc <= 0 || out_rows.start < 0 || out_cols.start < 0 || out_rows.end > dwt_length(image.rows, wavelet_) ||
      out_cols.end > dwt_length(image.cols, wavelet_))
    throw InputError("dwt2: requested output window outside the transform of a " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + " image");

  // Columns: output t (pywt sample c0 + t) is sum_m ce[m]*even[t+m] + co[m]*odd[t+m], the polyphase form of
  // out[o] = sum_j f[j] x[2o+1-j]; only kept samples are computed (filtering fused with decimation).
  const int base_c = 2 * out_cols.start + 2 - F;
  const int np = nc + h - 1;
  col_map_.resize(2 * np);
  for (int k = 0; k < 2 * np; ++k) col_map_[k] = mirror(base_c + k, image.cols);
  int interior_begin = 0;
  while (interior_begin < np && base_c + 2 * interior_begin < 0) ++interior_begin;
  int interior_end = np;
  while (interior_end > interior_begin && base_c + 2 * interior_end - 1 >= image.cols) --interior_end;
  even_.resize(np);
  odd_.resize(np);
  float ce_lo[12], co_lo[12], ce_hi[12], co_hi[12];
  for (int m = 0; m < h; ++m) {
    ce_lo[m] = lo_[2 * (h - 1 - m) + 1];
    co_lo[m] = lo_[2 * (h - 1 - m)];
    ce_hi[m] = hi_[2 * (h - 1 - m) + 1];
    co_hi[m] = hi_[2 * (h - 1 - m)];
  }

  // Rows: the column pass reads extended rows e = 0 .. 2*nr+F-3, i.e. input rows mirror(base_r + e).
  const int base_r = 2 * out_rows.start + 2 - F;
  const int ne = 2 * nr + F - 2;
  row_map_.resize(ne);
  int rmin = image.rows, rmax = -1;
  for (int e = 0; e < ne; ++e) {
    row_map_[e] = mirror(base_r + e, image.rows);
    rmin = std::min(rmin, row_map_[e]);
    rmax = std::max(rmax, row_map_[e]);
  }
  for (int& r : row_map_) r -= rmin;
  row_lo_.create(rmax - rmin + 1, nc, CV_32F);
  row_hi_.create(rmax - rmin + 1, nc, CV_32F);

  for (int r = rmin; r <= rmax; ++r) {
    switch (image.depth()) {
      case CV_8U:
        split_row(image.ptr<std::uint8_t>(r), col_map_, interior_begin, interior_end, base_c, even_.data(),
                  odd_.data(), np);
        break;
      case CV_16U:
        split_row(image.ptr<std::uint16_t>(r), col_map_, interior_begin, interior_end, base_c, even_.data(),
                  odd_.data(), np);
        break;
      default:
        split_row(image.ptr<float>(r), col_map_, interior_begin, interior_end, base_c, even_.data(), odd_.data(), np);
        break;
    }
    float* lo = row_lo_.ptr<float>(r - rmin);
    float* hi = row_hi_.ptr<float>(r - rmin);
    const float* ev = even_.data();
    const float* od = odd_.data();
    for (int t = 0; t < nc; ++t) {
      lo[t] = ce_lo[0] * ev[t] + co_lo[0] * od[t];
      hi[t] = ce_hi[0] * ev[t] + co_hi[0] * od[t];
    }
    for (int m = 1; m < h; ++m) {
      const float el = ce_lo[m], ol = co_lo[m], eh = ce_hi[m], oh = co_hi[m];
      const float* e = ev + m;
      const float* o = od + m;
      for (int t = 0; t < nc; ++t) {
        lo[t] += el * e[t] + ol * o[t];
        hi[t] += eh * e[t] + oh * o[t];
      }
    }
  }

  // Column pass: output row t = sum_j f[j] * extended row (2t + F - 1 - j), a weighted sum of whole rows.
  out.approx.create(nr, nc, CV_32F);
  out.horizontal.create(nr, nc, CV_32F);
  out.vertical.create(nr, nc, CV_32F);
  out.diagonal.create(nr, nc, CV_32F);
  for (int t = 0; t < nr; ++t) {
    float* a = out.approx.ptr<float>(t);
    float* hz = out.horizontal.ptr<float>(t);
    float* v = out.vertical.ptr<float>(t);
    float* d = out.diagonal.ptr<float>(t);
    std::fill(a, a + nc, 0.0f);
    std::fill(hz, hz + nc, 0.0f);
    std::fill(v, v + nc, 0.0f);
    std::fill(d, d + nc, 0.0f);
    for (int j = 0; j < F; ++j) {
      const int e = row_map_[2 * t + F - 1 - j];
      const float* rl = row_lo_.ptr<float>(e);
      const float* rh = row_hi_.ptr<float>(e);
      const float fl = lo_[j], fh = hi_[j];
      for (int c = 0; c < nc; ++c) {
        a[c] += fl * rl[c];
        hz[c] += fh * rl[c];
        v[c] += fl * rh[c];
        d[c] += fh * rh[c];
      }
    }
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
