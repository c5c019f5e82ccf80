// Compiling a kernel a second time for AVX2 (see dgtex/math/simd_level.hpp), without a second
// translation unit and without an ODR hazard.
//
// DGTEX_AVX2_KERNEL marks a function in an anonymous namespace as compiled for AVX2 and
// flattened: every call inside it is inlined, so the lane loops of the (ordinary, baseline)
// templates it calls are generated — and vectorised — with 256-bit registers. Only that
// function carries the target; the templates it inlines keep the baseline target, so any
// out-of-line copy of them the compiler emits (shared with other translation units under the
// ODR) is baseline code and safe on every CPU. Keep such a function to straight-line lane
// arithmetic: whatever it calls is inlined into it. Its outputs should be __restrict: they
// are parameters now, where in the baseline caller they were locals, and without it the
// vectoriser gives up on the alias checks. Not "fma": GCC contracts a·b + c into fused
// multiply-adds whenever FMA is available (its default -ffp-contract=fast), and the two
// instances must round alike.
#pragma once

#include "dgtex/math/simd_level.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DGTEX_HAS_AVX2_KERNELS 1
#define DGTEX_AVX2_KERNEL [[gnu::target("avx2"), gnu::flatten]]
#else
#define DGTEX_HAS_AVX2_KERNELS 0
#define DGTEX_AVX2_KERNEL
#endif

namespace dgtex::detail {

/// True when the AVX2 instance of a kernel should run.
inline bool use_avx2() {
#if DGTEX_HAS_AVX2_KERNELS
  return simd_level() == SimdLevel::avx2;
#else
  return false;
#endif
}

}  // namespace dgtex::detail
