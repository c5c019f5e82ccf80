// Branch-free finiteness checks over scalars and fixed-size Eigen matrices.
//
// x·0 is 0 for finite x and NaN for ±Inf or NaN, so a sum of such products is 0 exactly when
// every entry is finite (cheaper than Eigen's allFinite on small fixed-size data). Requires
// IEEE semantics: dgtex is never built with -ffast-math.
#pragma once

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

/// True when every scalar and every matrix entry given is finite.
template <class S, class... Ts>
bool all_finite(const Ts&... xs) {
  return (S(0) + ... + detail::zero_if_finite(xs)) == S(0);
}

}  // namespace dgtex
