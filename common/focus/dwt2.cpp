#include "focus/dwt2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "config/config_error.hpp"
#include "focus/simd_path.hpp"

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
FOCUSDEPTH_KERNEL_BODY void split_row(const T* src, const std::vector<int>& map, int interior_begin, int interior_end, int base, float* even,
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

// Row pass for H = F/2 taps per polyphase branch: lo[t] = sum_m ce_lo[m]*even[t+m] + co_lo[m]*odd[t+m] (and hi),
// the sums held in registers across the taps; the tap count is a template argument so the loop over t vectorises.
template <int H>
FOCUSDEPTH_KERNEL_BODY void row_kernel(const float* __restrict even, const float* __restrict odd, const float* taps, float* __restrict lo,
                float* __restrict hi, int n) {
  float cel[H], col[H], ceh[H], coh[H];  // local copies: provably unaliased by the stores
  for (int m = 0; m < H; ++m) {
    cel[m] = taps[m];
    col[m] = taps[H + m];
    ceh[m] = taps[2 * H + m];
    coh[m] = taps[3 * H + m];
  }
  for (int t = 0; t < n; ++t) {
    float sl = 0.0f, sh = 0.0f;
    for (int m = 0; m < H; ++m) {
      sl += cel[m] * even[t + m] + col[m] * odd[t + m];
      sh += ceh[m] * even[t + m] + coh[m] * odd[t + m];
    }
    lo[t] = sl;
    hi[t] = sh;
  }
}

// Column pass for F taps: each output row is a weighted sum of F rows of the row pass, four bands at once.
template <int F>
FOCUSDEPTH_KERNEL_BODY void column_kernel(const float* const* lo_rows, const float* const* hi_rows, const float* dec_lo, const float* dec_hi,
                   float* __restrict approx, float* __restrict horizontal, float* __restrict vertical,
                   float* __restrict diagonal, int n) {
  const float* l[F];
  const float* h[F];
  float fl[F], fh[F];
  for (int j = 0; j < F; ++j) {
    l[j] = lo_rows[j];
    h[j] = hi_rows[j];
    fl[j] = dec_lo[j];
    fh[j] = dec_hi[j];
  }
  for (int c = 0; c < n; ++c) {
    float sa = 0.0f, sh = 0.0f, sv = 0.0f, sd = 0.0f;
    for (int j = 0; j < F; ++j) {
      const float x = l[j][c], y = h[j][c];
      sa += fl[j] * x;
      sh += fh[j] * x;
      sv += fl[j] * y;
      sd += fh[j] * y;
    }
    approx[c] = sa;
    horizontal[c] = sh;
    vertical[c] = sv;
    diagonal[c] = sd;
  }
}

template <class T>
void split_baseline(const T* src, const std::vector<int>& map, int begin, int end, int base, float* even, float* odd,
                    int count) {
  split_row(src, map, begin, end, base, even, odd, count);
}
template <class T>
FOCUSDEPTH_TARGET_AVX2 void split_avx2(const T* src, const std::vector<int>& map, int begin, int end, int base,
                                       float* even, float* odd, int count) {
  split_row(src, map, begin, end, base, even, odd, count);
}
// One input row, converted to float and split into its polyphase parts, on the chosen path.
template <class T>
void split(bool avx2, const T* src, const std::vector<int>& map, int begin, int end, int base, float* even,
           float* odd, int count) {
  (avx2 ? split_avx2<T> : split_baseline<T>)(src, map, begin, end, base, even, odd, count);
}

using RowKernel = void (*)(const float*, const float*, const float*, float*, float*, int);
using ColumnKernel = void (*)(const float* const*, const float* const*, const float*, const float*, float*, float*,
                              float*, float*, int);

// Each kernel twice: for the build's baseline and for AVX2 (simd_path.hpp), the same body inlined into both.
template <int H>
void row_baseline(const float* e, const float* o, const float* taps, float* lo, float* hi, int n) {
  row_kernel<H>(e, o, taps, lo, hi, n);
}
template <int H>
FOCUSDEPTH_TARGET_AVX2 void row_avx2(const float* e, const float* o, const float* taps, float* lo, float* hi, int n) {
  row_kernel<H>(e, o, taps, lo, hi, n);
}
template <int F>
void column_baseline(const float* const* l, const float* const* h, const float* fl, const float* fh, float* a,
                     float* ho, float* v, float* d, int n) {
  column_kernel<F>(l, h, fl, fh, a, ho, v, d, n);
}
template <int F>
FOCUSDEPTH_TARGET_AVX2 void column_avx2(const float* const* l, const float* const* h, const float* fl,
                                        const float* fh, float* a, float* ho, float* v, float* d, int n) {
  column_kernel<F>(l, h, fl, fh, a, ho, v, d, n);
}

constexpr RowKernel kRowKernels[2][6] = {
    {row_baseline<1>, row_baseline<2>, row_baseline<3>, row_baseline<4>, row_baseline<5>, row_baseline<6>},
    {row_avx2<1>, row_avx2<2>, row_avx2<3>, row_avx2<4>, row_avx2<5>, row_avx2<6>}};
constexpr ColumnKernel kColumnKernels[2][6] = {
    {column_baseline<2>, column_baseline<4>, column_baseline<6>, column_baseline<8>, column_baseline<10>,
     column_baseline<12>},
    {column_avx2<2>, column_avx2<4>, column_avx2<6>, column_avx2<8>, column_avx2<10>, column_avx2<12>}};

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
  // Polyphase taps, reversed: ce = f[2(h-1-m)+1] multiplies even[t+m], co = f[2(h-1-m)] multiplies odd[t+m].
  float taps[4 * 6];
  for (int m = 0; m < h; ++m) {
    taps[m] = lo_[2 * (h - 1 - m) + 1];
    taps[h + m] = lo_[2 * (h - 1 - m)];
    taps[2 * h + m] = hi_[2 * (h - 1 - m) + 1];
    taps[3 * h + m] = hi_[2 * (h - 1 - m)];
  }
  const int path = active_simd_path() == SimdPath::avx2 ? 1 : 0;
  const RowKernel row_kernel = kRowKernels[path][h - 1];
  const ColumnKernel column_kernel = kColumnKernels[path][h - 1];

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
        split(path == 1, image.ptr<std::uint8_t>(r), col_map_, interior_begin, interior_end, base_c, even_.data(),
              odd_.data(), np);
        break;
      case CV_16U:
        split(path == 1, image.ptr<std::uint16_t>(r), col_map_, interior_begin, interior_end, base_c, even_.data(),
              odd_.data(), np);
        break;
      default:
        split(path == 1, image.ptr<float>(r), col_map_, interior_begin, interior_end, base_c, even_.data(), odd_.data(), np);
        break;
    }
    row_kernel(even_.data(), odd_.data(), taps, row_lo_.ptr<float>(r - rmin), row_hi_.ptr<float>(r - rmin), nc);
  }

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
