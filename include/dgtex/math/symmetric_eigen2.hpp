// The eigen-decomposition of a symmetric 2×2 [[a, b], [b, c]] in closed form — the one kernel
// behind principal curvatures (§1.7), footprint ellipses (§1.10) and wavefront axes (§12).
//
// λ1,2 = (a + c)/2 ± √(((a − c)/2)² + b²); the λ1 eigenvector is (λ1 − c, b) or (b, λ1 − a),
// whichever has no cancellation — the direction of formulas.md §12's robust
// θ = ½ atan2(2b, a − c), without trigonometry and without the seed's 0/0 at b = 0.
// When λ1 = λ2 every direction is an eigenvector and (1, 0) is returned.
#pragma once

#include <cmath>

#include "dgtex/math/conventions.hpp"

namespace dgtex {

template <class S>
struct SymmetricEigen2 {
  S lambda1;   ///< the larger eigenvalue
  S lambda2;   ///< the smaller
  Vec2<S> v1;  ///< unit eigenvector of λ1; λ2's is (−v1(1), v1(0))
};

namespace detail {
/// The closed form in plain scalars, for kernels that loop over points: inlined into such a
/// loop, this vectorises; returning Eigen's Vec2 from inside the loop stopped the batched
/// neighbourhood kernel from vectorising. (v0, v1) is the unit λ1 eigenvector.
template <class S>
struct Eigen2Scalars {
  S lambda1, lambda2, v0, v1;
};
template <class S>
[[gnu::always_inline]] inline Eigen2Scalars<S> symmetric_eigen2_scalars(S a, S b, S c) {
  // Selects only, no branches.
  const S mean = (a + c) / 2, h = (a - c) / 2;
  const S r = std::sqrt(h * h + b * b);
  const S w0 = h >= S(0) ? h + r : b, w1 = h >= S(0) ? b : r - h;
  const S len2 = w0 * w0 + w1 * w1;
  const S inv_len = S(1) / std::sqrt(len2);
  return {mean + r, mean - r, len2 > S(0) ? w0 * inv_len : S(1), len2 > S(0) ? w1 * inv_len : S(0)};
}
}  // namespace detail

template <class S>
SymmetricEigen2<S> symmetric_eigen2(S a, S b, S c) {
  const detail::Eigen2Scalars<S> e = detail::symmetric_eigen2_scalars(a, b, c);
  return {e.lambda1, e.lambda2, Vec2<S>(e.v0, e.v1)};
}

}  // namespace dgtex
