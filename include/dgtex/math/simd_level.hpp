// Which instruction set dgtex's batched kernels run with. The library is built for the
// generic x86-64 baseline (SSE2) so that it runs on every x86-64 CPU; the lane loops of its
// batched neighbourhood and pixel-footprint kernels — neighborhoods(), pixel_footprints() —
// are compiled a second time for AVX2 and picked at run time when the CPU has AVX2 (the
// batched Texture::sample() runs its baseline instance only: see texture.cpp). Both
// compute the same IEEE operations in the same order (the AVX2 instance does not use FMA, so no
// multiply-adds are fused that the baseline rounds twice), so their results are bit-identical; only
// the SIMD width differs. One exception, before the kernels: in double, the built-in surfaces'
// block sines and cosines come from glibc's libmvec, four at a time with AVX2 and two with SSE,
// and those two differ in the last bit for about one argument in five (within 4 ulp, tested).
#pragma once

#include <string_view>

namespace dgtex {

enum class SimdLevel {
  baseline,  ///< the build's own target (generic x86-64: SSE2); every other architecture
  avx2,      ///< x86-64 with AVX2 (Intel since 2013, AMD since 2015)
};

std::string_view to_string(SimdLevel level);

/// The level the batched kernels use now: the best the CPU supports, unless the environment
/// variable DGTEX_SIMD=baseline (read once, at the first call) or set_simd_level() asked for
/// less.
SimdLevel simd_level();

/// The best level this CPU and this build support.
SimdLevel supported_simd_level();

/// Ask for a level (e.g. to compare the two, or to rule out a CPU-specific difference); a
/// level the CPU cannot run is clamped to supported_simd_level(). Returns the level now in
/// use. Not synchronised with kernels running on other threads: set it before starting them.
SimdLevel set_simd_level(SimdLevel level);

}  // namespace dgtex
