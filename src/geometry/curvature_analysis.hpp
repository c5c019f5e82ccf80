// Private: the curvature analysis shared by the parametric and implicit neighbourhoods, so
// that K, H, κ1, κ2 and the principal directions are computed by one kernel.
#pragma once

#include <cmath>

#include "dgtex/geometry/neighborhood.hpp"

namespace dgtex::detail {

/// Fills K, H, κ1 ≥ κ2 and the principal directions of `nb` from its normal, tangents and
/// curvature tensor D. `cross_len` = |x_u × x_v| > 0 (so det G = cross_len²).
template <class S>
void analyse_curvature(Neighborhood<S>& nb, S cross_len) {
  const Mat2<S>& d = nb.curvature;
  const S inv_cross = S(1) / cross_len;
  // §1.8 with Lagrange's det G = |x_u × x_v|² (no cancellation).
  nb.gaussian_curvature = (d(0, 0) * d(1, 1) - d(0, 1) * d(1, 0)) * (inv_cross * inv_cross);

  // In the orthonormal tangent frame e1 = x_u/|x_u|, e2 = n × e1 the tangents are the lower
  // triangular L = T Eᵀ = [[|x_u|, 0], [x_v·e1, |x_u × x_v|/|x_u|]] (G = L Lᵀ), and the shape
  // operator is the symmetric S = L⁻¹ D L⁻ᵀ = [[a, b], [b, c]], written out below.
  const Vec3<S>& xu = nb.tangents.row(0);
  const S l00 = xu.norm();
  const S alpha = S(1) / l00;  // L⁻¹ = [[α, 0], [β, γ]]
  const Vec3<S> e1 = xu * alpha;
  const Vec3<S> e2 = nb.normal.cross(e1);
  const S l10 = nb.tangents.row(1).dot(e1);
  const S gamma = l00 * inv_cross, beta = -l10 * alpha * gamma;  // γ = 1/l11 = |x_u|/|x_u × x_v|
  const S a = alpha * alpha * d(0, 0);
  const S b = alpha * (beta * d(0, 0) + gamma * d(0, 1));
  const S c = beta * beta * d(0, 0) + 2 * beta * gamma * d(0, 1) + gamma * gamma * d(1, 1);
  nb.mean_curvature = (a + c) / 2;
  const S h = (a - c) / 2;
  const S r = std::sqrt(h * h + b * b);  // curvatures squared cannot overflow in practice
  nb.kappa1 = nb.mean_curvature + r;
  nb.kappa2 = nb.mean_curvature - r;
  // The κ1 eigenvector, (κ1 − c, b) or (b, κ1 − a), whichever has no cancellation: the same
  // direction as the robust θ = ½ atan2(2b, a − c) of formulas.md §12, without trigonometry.
  // At an umbilic (r = 0) every direction is principal and e1 is taken.
  Vec2<S> w = h >= S(0) ? Vec2<S>(h + r, b) : Vec2<S>(b, r - h);
  const S len2 = w.squaredNorm();
  w = len2 > S(0) ? Vec2<S>(w * (S(1) / std::sqrt(len2))) : Vec2<S>(1, 0);
  nb.direction1 = w(0) * e1 + w(1) * e2;
  nb.direction2 = nb.normal.cross(nb.direction1);
}

/// x·0 is 0 for finite x and NaN for ±Inf or NaN, so a sum of such products is 0 exactly when
/// every entry is finite (branch-free, and cheaper than Eigen's allFinite here). Requires
/// IEEE semantics: dgtex is never built with -ffast-math.
template <class S, int R, int C>
S zero_if_finite(const Eigen::Matrix<S, R, C>& m) {
  return (m.array() * S(0)).sum();
}
template <class S>
S zero_if_finite(S x) {
  return x * S(0);
}
template <class S, class... Ts>
bool all_finite(const Ts&... xs) {
  return (S(0) + ... + zero_if_finite(xs)) == S(0);
}

/// True when every *computed* field is finite. The copied inputs (position, tangents,
/// Hessian) were checked on entry and the normal is finite once |x_u × x_v| is finite and > 0.
template <class S>
bool computed_fields_finite(const Neighborhood<S>& nb) {
  return all_finite<S>(nb.metric, nb.curvature, nb.gaussian_curvature, nb.mean_curvature, nb.kappa1,
                       nb.kappa2, nb.direction1, nb.direction2);
}

/// An invalid neighbourhood: position and uv kept where finite, everything else zero.
template <class S>
Neighborhood<S> invalid(Status why, const Vec3<S>& position, Vec2<S> uv, NormalSource src) {
  Neighborhood<S> nb;
  nb.status = why;
  nb.normal_source = src;
  if (all_finite<S>(position)) nb.position = position;
  if (all_finite<S>(uv)) nb.uv = uv;
  return nb;
}

}  // namespace dgtex::detail
