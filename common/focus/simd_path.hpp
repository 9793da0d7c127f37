#pragma once
// Which instruction set the focus kernels run on. The build targets baseline x86-64 (SSE2) so its binaries run on any
// vehicle computer; the hot loops are compiled a second time for AVX2 with FMA and picked at run time when the CPU
// has both. The baseline path is the reference: every sample a product rounded, then added, in a fixed order. The
// AVX2 path computes the same sums in the same order, but the wavelet filters' (and level 2's weighting) multiply-adds
// are single FMAs, one rounding instead of two: a third fewer instructions where most of the time goes, and results
// within a few float roundings of the baseline's (tests/unit/focus/test_simd_path.cpp holds them to 1e-5 of the
// measure's maximum; the choice changes speed, not the depth maps).
//
// FOCUSDEPTH_FOCUS_SIMD=baseline in the environment (read once, at the first frame) forces the baseline path, e.g. to
// compare the two on one machine; force_simd_path does the same from code (tests, benchmarks).
#include <optional>

namespace focusdepth {

enum class SimdPath { baseline, avx2 };

// The path the focus kernels use now.
SimdPath active_simd_path();
// True if this CPU can run path p.
bool simd_path_supported(SimdPath p);
// Overrides the choice (nullopt: back to the CPU's and the environment's); a path the CPU lacks falls back to
// baseline. Not thread-safe against frames being computed: set it before.
void force_simd_path(std::optional<SimdPath> p);
const char* simd_path_name(SimdPath p);

}  // namespace focusdepth

// Marks a kernel's AVX2 clone. GCC and Clang inline the always_inline body into it and vectorise it 8 floats wide.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FOCUSDEPTH_HAVE_AVX2_PATH 1
#define FOCUSDEPTH_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define FOCUSDEPTH_HAVE_AVX2_PATH 0
#define FOCUSDEPTH_TARGET_AVX2
#endif
#define FOCUSDEPTH_KERNEL_BODY inline __attribute__((always_inline))

namespace focusdepth {

// a * b + c in one rounding. Only in kernels inlined into an AVX2 clone (which has FMA): elsewhere it is a libm call.
FOCUSDEPTH_KERNEL_BODY float fused_mul_add(float a, float b, float c) { return __builtin_fmaf(a, b, c); }
// a * b + c: fused on the AVX2 path, on the baseline the product rounded, then added (the reference).
template <bool Fused>
FOCUSDEPTH_KERNEL_BODY float mul_add(float a, float b, float c) {
  if constexpr (Fused) {
    return fused_mul_add(a, b, c);
  } else {
    return a * b + c;
  }
}

}  // namespace focusdepth
