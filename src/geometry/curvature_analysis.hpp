// Private: the curvature analysis shared by the parametric and implicit neighbourhoods, so
// that K, H, κ1, κ2 and the principal directions are computed by one kernel.
#pragma once

#include <cmath>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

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
  const SymmetricEigen2<S> eig = symmetric_eigen2(a, b, c);
  nb.mean_curvature = (a + c) / 2;
  nb.kappa1 = eig.lambda1;
  nb.kappa2 = eig.lambda2;
  const Vec2<S>& w = eig.v1;  // at an umbilic, e1
  nb.direction1 = w(0) * e1 + w(1) * e2;
  nb.direction2 = nb.normal.cross(nb.direction1);
}

/// True when every *computed* field is finite. The copied inputs (position, tangents,
/// Hessian) were checked on entry and the normal is finite once |x_u × x_v| is finite and > 0.
template <class S>
bool computed_fields_finite(const Neighborhood<S>& nb) {
  return all_finite<S>(nb.metric, nb.curvature, nb.gaussian_curvature, nb.mean_curvature, nb.kappa1,
                       nb.kappa2, nb.direction1, nb.direction2);
}

/// Turns `nb` into an invalid neighbourhood in place (every field zero but position and uv,
/// where finite). In place, so that kernels return one named object and keep NRVO.
template <class S>
void make_invalid(Neighborhood<S>& nb, Status why, const Vec3<S>& position, Vec2<S> uv) {
  const NormalSource src = nb.normal_source;
  nb = Neighborhood<S>{};
  nb.status = why;
  nb.normal_source = src;
  if (all_finite<S>(position)) nb.position = position;
  if (all_finite<S>(uv)) nb.uv = uv;
}

}  // namespace dgtex::detail
