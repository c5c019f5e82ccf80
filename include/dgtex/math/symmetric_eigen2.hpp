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

template <class S>
SymmetricEigen2<S> symmetric_eigen2(S a, S b, S c) {
  const S mean = (a + c) / 2, h = (a - c) / 2;
  const S r = std::sqrt(h * h + b * b);
  Vec2<S> w = h >= S(0) ? Vec2<S>(h + r, b) : Vec2<S>(b, r - h);
  const S len2 = w.squaredNorm();
  w = len2 > S(0) ? Vec2<S>(w * (S(1) / std::sqrt(len2))) : Vec2<S>(1, 0);
  return {mean + r, mean - r, w};
}

}  // namespace dgtex
