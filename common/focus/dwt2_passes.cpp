#include "focus/dwt2_passes.hpp"

#include <cstdint>

#if FOCUSDEPTH_HAVE_AVX2_PATH
#include <immintrin.h>
#endif

namespace focusdepth::detail {
namespace {

// Restrict: 8-bit samples are char-typed, which may alias anything, so without it the loops cannot be vectorised.
template <class T>
FOCUSDEPTH_KERNEL_BODY void split_row(const T* __restrict src, const std::vector<int>& map, int interior_begin,
                                      int interior_end, int base, float* __restrict even, float* __restrict odd,
                                      int count) {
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
// Fused: each product added by one FMA (the AVX2 path); else multiplied, then added, in the baseline's order.
template <int H, bool Fused>
FOCUSDEPTH_KERNEL_BODY void row_kernel(const float* __restrict even, const float* __restrict odd, const float* taps,
                                       float* __restrict lo, float* __restrict hi, int n) {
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
      if constexpr (Fused) {
        sl = fused_mul_add(col[m], odd[t + m], fused_mul_add(cel[m], even[t + m], sl));
        sh = fused_mul_add(coh[m], odd[t + m], fused_mul_add(ceh[m], even[t + m], sh));
      } else {
        sl += cel[m] * even[t + m] + col[m] * odd[t + m];
        sh += ceh[m] * even[t + m] + coh[m] * odd[t + m];
      }
    }
    lo[t] = sl;
    hi[t] = sh;
  }
}

// Column pass for F taps: one output row of two bands, the low- and high-pass filters down F rows of the row pass.
// Two bands a pass, not four: the F taps of both filters and two sums fill the 16 vector registers, so each input
// row is loaded once (with four, the compiler loads each row twice).
template <int F, bool Fused>
FOCUSDEPTH_KERNEL_BODY void column_pair(const float* const* rows, const float* dec_lo, const float* dec_hi,
                                        float* __restrict low, float* __restrict high, int n) {
  const float* x[F];
  float fl[F], fh[F];
  for (int j = 0; j < F; ++j) {
    x[j] = rows[j];
    fl[j] = dec_lo[j];
    fh[j] = dec_hi[j];
  }
  for (int c = 0; c < n; ++c) {
    float sl = 0.0f, sh = 0.0f;
    for (int j = 0; j < F; ++j) {
      const float v = x[j][c];
      sl = mul_add<Fused>(fl[j], v, sl);
      sh = mul_add<Fused>(fh[j], v, sh);
    }
    low[c] = sl;
    high[c] = sh;
  }
}

// The four bands: approx and horizontal from the rows' low-pass outputs, vertical and diagonal from their high-pass.
template <int F, bool Fused>
FOCUSDEPTH_KERNEL_BODY void column_kernel(const float* const* lo_rows, const float* const* hi_rows, const float* dec_lo,
                                          const float* dec_hi, float* approx, float* horizontal, float* vertical,
                                          float* diagonal, int n) {
  column_pair<F, Fused>(lo_rows, dec_lo, dec_hi, approx, horizontal, n);
  column_pair<F, Fused>(hi_rows, dec_lo, dec_hi, vertical, diagonal, n);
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
void split(bool avx2, const T* src, const std::vector<int>& map, int begin, int end, int base, float* even, float* odd,
           int count) {
  (avx2 ? split_avx2<T> : split_baseline<T>)(src, map, begin, end, base, even, odd, count);
}

using RowKernel = void (*)(const float*, const float*, const float*, float*, float*, int);
using ColumnKernel = Dwt2ColumnKernel;

// Each kernel twice: for the build's baseline and for AVX2 (simd_path.hpp), the same body inlined into both.
template <int H>
void row_baseline(const float* e, const float* o, const float* taps, float* lo, float* hi, int n) {
  row_kernel<H, false>(e, o, taps, lo, hi, n);
}
#if FOCUSDEPTH_HAVE_AVX2_PATH
// row_kernel<H, true> written with intrinsics, the same FMAs in the same order; each input vector is loaded once for
// both filters (see column_pair_avx2).
template <int H>
FOCUSDEPTH_TARGET_AVX2 void row_avx2(const float* even, const float* odd, const float* taps, float* __restrict lo,
                                     float* __restrict hi, int n) {
  __m256 cel[H], col[H], ceh[H], coh[H];
  for (int m = 0; m < H; ++m) {
    cel[m] = _mm256_set1_ps(taps[m]);
    col[m] = _mm256_set1_ps(taps[H + m]);
    ceh[m] = _mm256_set1_ps(taps[2 * H + m]);
    coh[m] = _mm256_set1_ps(taps[3 * H + m]);
  }
  int t = 0;
  for (; t + 8 <= n; t += 8) {
    __m256 sl = _mm256_setzero_ps(), sh = _mm256_setzero_ps();
    for (int m = 0; m < H; ++m) {
      __m256 e = _mm256_loadu_ps(even + t + m), o = _mm256_loadu_ps(odd + t + m);
      __asm__("" : "+x"(e), "+x"(o));
      sl = _mm256_fmadd_ps(col[m], o, _mm256_fmadd_ps(cel[m], e, sl));
      sh = _mm256_fmadd_ps(coh[m], o, _mm256_fmadd_ps(ceh[m], e, sh));
    }
    _mm256_storeu_ps(lo + t, sl);
    _mm256_storeu_ps(hi + t, sh);
  }
  if (t < n) row_kernel<H, true>(even + t, odd + t, taps, lo + t, hi + t, n - t);
}
#else
template <int H>
void row_avx2(const float* e, const float* o, const float* taps, float* lo, float* hi, int n) {
  row_kernel<H, false>(e, o, taps, lo, hi, n);
}
#endif
template <int F>
void column_baseline(const float* const* l, const float* const* h, const float* fl, const float* fh, float* a,
                     float* ho, float* v, float* d, int n) {
  column_kernel<F, false>(l, h, fl, fh, a, ho, v, d, n);
}
#if FOCUSDEPTH_HAVE_AVX2_PATH
// column_pair<F, true> written with intrinsics, the same FMAs in the same order: left to itself, GCC loads each row
// twice (folded into each of its two FMAs), and the pass is bound by its loads.
template <int F>
FOCUSDEPTH_TARGET_AVX2 void column_pair_avx2(const float* const* rows, const float* dec_lo, const float* dec_hi,
                                             float* __restrict low, float* __restrict high, int n) {
  __m256 fl[F], fh[F];
  for (int j = 0; j < F; ++j) {
    fl[j] = _mm256_set1_ps(dec_lo[j]);
    fh[j] = _mm256_set1_ps(dec_hi[j]);
  }
  int c = 0;
  for (; c + 8 <= n; c += 8) {
    __m256 sl = _mm256_setzero_ps(), sh = _mm256_setzero_ps();
    for (int j = 0; j < F; ++j) {
      __m256 v = _mm256_loadu_ps(rows[j] + c);
      __asm__("" : "+x"(v));  // one register, not one load folded into each FMA
      sl = _mm256_fmadd_ps(fl[j], v, sl);
      sh = _mm256_fmadd_ps(fh[j], v, sh);
    }
    _mm256_storeu_ps(low + c, sl);
    _mm256_storeu_ps(high + c, sh);
  }
  if (c < n) {
    const float* rest[F];
    for (int j = 0; j < F; ++j) rest[j] = rows[j] + c;
    column_pair<F, true>(rest, dec_lo, dec_hi, low + c, high + c, n - c);
  }
}
template <int F>
FOCUSDEPTH_TARGET_AVX2 void column_avx2(const float* const* l, const float* const* h, const float* fl, const float* fh,
                                        float* a, float* ho, float* v, float* d, int n) {
  column_pair_avx2<F>(l, fl, fh, a, ho, n);
  column_pair_avx2<F>(h, fl, fh, v, d, n);
}
#else
template <int F>
void column_avx2(const float* const* l, const float* const* h, const float* fl, const float* fh, float* a, float* ho,
                 float* v, float* d, int n) {
  column_kernel<F, false>(l, h, fl, fh, a, ho, v, d, n);
}
#endif

constexpr RowKernel kRowKernels[2][6] = {
    {row_baseline<1>, row_baseline<2>, row_baseline<3>, row_baseline<4>, row_baseline<5>, row_baseline<6>},
    {row_avx2<1>, row_avx2<2>, row_avx2<3>, row_avx2<4>, row_avx2<5>, row_avx2<6>}};
constexpr ColumnKernel kColumnKernels[2][6] = {
    {column_baseline<2>, column_baseline<4>, column_baseline<6>, column_baseline<8>, column_baseline<10>,
     column_baseline<12>},
    {column_avx2<2>, column_avx2<4>, column_avx2<6>, column_avx2<8>, column_avx2<10>, column_avx2<12>}};

}  // namespace

int mirror(int i, int n) {
  const int period = 2 * n;
  int m = i % period;
  if (m < 0) m += period;
  return m >= n ? period - 1 - m : m;
}

void Dwt2RowPass::configure(int cols, cv::Range out_cols, const std::vector<float>& dec_lo,
                            const std::vector<float>& dec_hi, SimdPath path) {
  path_ = path;
  const int F = static_cast<int>(dec_lo.size());
  const int h = F / 2;
  if (cols == cols_ && out_cols.start == first_ && out_cols.size() == nc_ && h == taps_per_branch_) return;
  cols_ = cols;
  first_ = out_cols.start;
  nc_ = out_cols.size();
  taps_per_branch_ = h;
  // Output t (pywt sample first + t) is sum_m ce[m]*even[t+m] + co[m]*odd[t+m], the polyphase form of
  // out[o] = sum_j f[j] x[2o+1-j].
  base_ = 2 * first_ + 2 - F;
  const int np = nc_ + h - 1;
  col_map_.resize(2 * np);
  for (int k = 0; k < 2 * np; ++k) col_map_[k] = mirror(base_ + k, cols);
  interior_begin_ = 0;
  while (interior_begin_ < np && base_ + 2 * interior_begin_ < 0) ++interior_begin_;
  interior_end_ = np;
  while (interior_end_ > interior_begin_ && base_ + 2 * interior_end_ - 1 >= cols) --interior_end_;
  even_.resize(np);
  odd_.resize(np);
  // Polyphase taps, reversed: ce = f[2(h-1-m)+1] multiplies even[t+m], co = f[2(h-1-m)] multiplies odd[t+m].
  for (int m = 0; m < h; ++m) {
    taps_[m] = dec_lo[2 * (h - 1 - m) + 1];
    taps_[h + m] = dec_lo[2 * (h - 1 - m)];
    taps_[2 * h + m] = dec_hi[2 * (h - 1 - m) + 1];
    taps_[3 * h + m] = dec_hi[2 * (h - 1 - m)];
  }
}

void Dwt2RowPass::filter(const void* row, int depth, float* lo, float* hi) {
  const bool avx2 = path_ == SimdPath::avx2;
  const int np = static_cast<int>(even_.size());
  switch (depth) {
    case CV_8U:
      split(avx2, static_cast<const std::uint8_t*>(row), col_map_, interior_begin_, interior_end_, base_, even_.data(),
            odd_.data(), np);
      break;
    case CV_16U:
      split(avx2, static_cast<const std::uint16_t*>(row), col_map_, interior_begin_, interior_end_, base_, even_.data(),
            odd_.data(), np);
      break;
    default:
      split(avx2, static_cast<const float*>(row), col_map_, interior_begin_, interior_end_, base_, even_.data(),
            odd_.data(), np);
      break;
  }
  kRowKernels[avx2 ? 1 : 0][taps_per_branch_ - 1](even_.data(), odd_.data(), taps_, lo, hi, nc_);
}

Dwt2ColumnKernel dwt2_column_kernel(int filter_length, SimdPath path) {
  return kColumnKernels[path == SimdPath::avx2 ? 1 : 0][filter_length / 2 - 1];
}

}  // namespace focusdepth::detail
