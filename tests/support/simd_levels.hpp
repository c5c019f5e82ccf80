// Test support: run a computation under each SIMD level this CPU supports (see
// dgtex/math/simd_level.hpp) and compare the results bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>
#include <vector>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/math/simd_level.hpp"

namespace dgtex::test {

/// Calls f() with the baseline level, then with AVX2 when the CPU has it; restores the level
/// the test started with. Returns the levels it ran (one on a CPU without AVX2: the caller
/// should then GTEST_SKIP, since nothing was compared).
template <class F>
std::vector<SimdLevel> for_each_simd_level(F&& f) {
  const SimdLevel before = simd_level();
  std::vector<SimdLevel> ran;
  for (SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2}) {
    if (set_simd_level(level) != level) continue;
    ran.push_back(level);
    f(level);
  }
  set_simd_level(before);
  return ran;
}

/// Expects holds() — e.g. "this kernel takes its AVX2 path" — under the AVX2 level and not
/// under the baseline; returns whether the CPU had AVX2 (if not, the caller should GTEST_SKIP).
template <class F>
bool expect_exactly_under_avx2(F&& holds) {
  int avx2 = 0;
  for_each_simd_level([&](SimdLevel level) {
    EXPECT_EQ(holds(), level == SimdLevel::avx2) << to_string(level);
    avx2 += level == SimdLevel::avx2;
  });
  return avx2 > 0;
}

/// Same bits: NaN equals the same NaN, and −0 differs from +0 (a rounding difference
/// between the two instances would show up here where EXPECT_EQ would hide it).
template <class T>
bool same_bits(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// The same for an Eigen matrix or array, coefficient by coefficient (no padding compared).
template <class M>
bool same_coefficients(const M& a, const M& b) {
  for (int k = 0; k < int(a.size()); ++k)
    if (!same_bits(a.data()[k], b.data()[k])) return false;
  return true;
}

/// Every field of two neighbourhoods, bit for bit.
template <class S>
bool same_neighborhood(const Neighborhood<S>& a, const Neighborhood<S>& b) {
  return same_coefficients(a.position, b.position) && same_coefficients(a.normal, b.normal) &&
         same_coefficients(a.uv, b.uv) && same_coefficients(a.tangents, b.tangents) &&
         same_coefficients(a.hessian[0], b.hessian[0]) &&
         same_coefficients(a.hessian[1], b.hessian[1]) &&
         same_coefficients(a.hessian[2], b.hessian[2]) && same_coefficients(a.metric, b.metric) &&
         same_coefficients(a.curvature, b.curvature) &&
         same_bits(a.gaussian_curvature, b.gaussian_curvature) &&
         same_bits(a.mean_curvature, b.mean_curvature) && same_bits(a.kappa1, b.kappa1) &&
         same_bits(a.kappa2, b.kappa2) && same_coefficients(a.direction1, b.direction1) &&
         same_coefficients(a.direction2, b.direction2) && a.normal_source == b.normal_source &&
         a.flipped == b.flipped && a.status == b.status;
}

/// A surface seen through its one-point derivatives only, so that fill_derivatives() evaluates
/// it point by point — with std::sin/cos, the same under every SIMD level. The built-ins'
/// block evaluation is not (libmvec's AVX2 sin/cos and the SSE or Eigen ones differ in the last
/// bit, src/geometry/sincos.cpp), so this is how the kernels after it are compared bit for
/// bit; the block evaluation itself is compared to a few ulp.
template <class Surface>
struct OnePointAtATime {
  const Surface& surface;
  template <class S>
  auto derivatives(S u, S v) const {
    return surface.derivatives(u, v);
  }
};

/// The surface as the bit-for-bit comparisons of SIMD levels take it (see OnePointAtATime).
template <class Surface, class F>
decltype(auto) with_level_independent_derivatives(const Surface& surface, F&& f) {
  return f(OnePointAtATime<Surface>{surface});
}

}  // namespace dgtex::test
