// Every benchmark binary's context header says which SIMD level dgtex's batched kernels ran
// with (dgtex/math/simd_level.hpp): "dgtex_simd_level: avx2", or "baseline" on a CPU without
// AVX2 or under DGTEX_SIMD=baseline — so that a recorded figure says what it measured.
#include <benchmark/benchmark.h>

#include <string>

#include "dgtex/math/simd_level.hpp"

namespace {

const bool registered = [] {
  benchmark::AddCustomContext("dgtex_simd_level",
                              std::string(dgtex::to_string(dgtex::simd_level())));
  return true;
}();

}  // namespace
