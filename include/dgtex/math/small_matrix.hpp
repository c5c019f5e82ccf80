// Closed-form 2×2 adjugate and inverse (the seed uses both: §2's reduced tangent solve, §9.1,
// §10's adjoint). Small enough to write out; tests check them against Eigen's inverse.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "dgtex/math/conventions.hpp"

namespace dgtex {

/// adj(M), so that M·adj(M) = det(M)·I. Defined for every M, singular or not.
template <class S>
constexpr Mat2<S> adjugate(const Mat2<S>& m) {
  Mat2<S> a;
  a << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
  return a;
}

/// M⁻¹, or nullopt when M is singular to working precision: |det| ≤ 8ε(|m00 m11| + |m01 m10|)
/// (the determinant is then all rounding noise) or not finite.
template <class S>
std::optional<Mat2<S>> inverse(const Mat2<S>& m) {
  const S p = m(0, 0) * m(1, 1);
  const S q = m(0, 1) * m(1, 0);
  const S det = p - q;
  const S noise = S(8) * std::numeric_limits<S>::epsilon() * (std::abs(p) + std::abs(q));
  if (!(std::abs(det) > noise) || !std::isfinite(det)) return std::nullopt;
  Mat2<S> inv = adjugate(m) / det;
  if (!inv.allFinite()) return std::nullopt;
  return inv;
}

}  // namespace dgtex
