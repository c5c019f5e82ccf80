// Branch-free finiteness checks over scalars and fixed-size Eigen matrices.
//
// x·0 is 0 for finite x and NaN for ±Inf or NaN, so a sum of such products is 0 exactly when
// every entry is finite (cheaper than Eigen's allFinite on small fixed-size data). Requires
// IEEE semantics: dgtex is never built with -ffast-math.
#pragma once

#include <array>

#include "dgtex/math/conventions.hpp"

namespace dgtex {

namespace detail {
template <class S, int R, int C, int O, int MR, int MC>
S zero_if_finite(const Eigen::Matrix<S, R, C, O, MR, MC>& m) {
  return (m.array() * S(0)).sum();
}
template <class S>
S zero_if_finite(S x) {
  return x * S(0);
}
}  // namespace detail

/// True when every scalar and every matrix entry given is finite. The partial sums are added
/// pairwise (a tree of depth log n, not a chain of n dependent additions: this check sits at
/// the end of latency-bound kernels).
template <class S, class... Ts>
bool all_finite(const Ts&... xs) {
  std::array<S, sizeof...(Ts)> z{detail::zero_if_finite(xs)...};
  for (std::size_t stride = 1; stride < z.size(); stride *= 2)
    for (std::size_t i = 0; i + stride < z.size(); i += 2 * stride)
      z[i] += z[i + stride];
  return z[0] == S(0);
}

}  // namespace dgtex
