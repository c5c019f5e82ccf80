#include "dgtex/math/simd_level.hpp"

#include <atomic>
#include <cstdlib>
#include <string_view>

#include "internal/dispatch.hpp"

namespace dgtex {

namespace {

SimdLevel detect() {
#if DGTEX_HAS_AVX2_KERNELS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return SimdLevel::avx2;
#endif
  return SimdLevel::baseline;
}

SimdLevel from_environment() {
  const SimdLevel best = detect();
  const char* env = std::getenv("DGTEX_SIMD");
  if (env && std::string_view(env) == "baseline") return SimdLevel::baseline;
  return best;
}

std::atomic<SimdLevel>& current() {
  static std::atomic<SimdLevel> level{from_environment()};
  return level;
}

}  // namespace

std::string_view to_string(SimdLevel level) {
  return level == SimdLevel::avx2 ? "avx2" : "baseline";
}

SimdLevel simd_level() {
  return current().load(std::memory_order_relaxed);
}

SimdLevel supported_simd_level() {
  static const SimdLevel best = detect();
  return best;
}

SimdLevel set_simd_level(SimdLevel level) {
  const SimdLevel effective =
      level == SimdLevel::avx2 ? supported_simd_level() : SimdLevel::baseline;
  current().store(effective, std::memory_order_relaxed);
  return effective;
}

}  // namespace dgtex
