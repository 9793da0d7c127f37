#include "focus/simd_path.hpp"

#include <cstdlib>
#include <cstring>

namespace focusdepth {
namespace {

SimdPath from_cpu_and_environment() {
  const char* forced = std::getenv("FOCUSDEPTH_FOCUS_SIMD");
  if (forced != nullptr && std::strcmp(forced, "baseline") == 0) return SimdPath::baseline;
  return simd_path_supported(SimdPath::avx2) ? SimdPath::avx2 : SimdPath::baseline;
}

std::optional<SimdPath>& forced_path() {
  static std::optional<SimdPath> p;
  return p;
}

}  // namespace

bool simd_path_supported(SimdPath p) {
  if (p == SimdPath::baseline) return true;
#if FOCUSDEPTH_HAVE_AVX2_PATH
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

SimdPath active_simd_path() {
  static const SimdPath detected = from_cpu_and_environment();
  const std::optional<SimdPath>& forced = forced_path();
  return forced ? *forced : detected;
}

void force_simd_path(std::optional<SimdPath> p) {
  if (p && !simd_path_supported(*p)) p = SimdPath::baseline;
  forced_path() = p;
}

const char* simd_path_name(SimdPath p) { return p == SimdPath::avx2 ? "avx2" : "baseline"; }

}  // namespace focusdepth
