// Private: the curvature analysis shared by the parametric and implicit neighbourhoods, so
// that K, H, κ1, κ2 and the principal directions are computed by one kernel.
#pragma once

#include <cmath>

#include "dgtex/geometry/neighborhood.hpp"

namespace dgtex::detail {

/// Fills K, H, κ1 ≥ κ2 and the principal directions of `nb` from its normal, tangents,
/// metric and curvature tensor. `inv_metric` is G⁻¹ and `det_metric` det G (callers have
/// them in a better-conditioned form than re-deriving from G).
template <class S>
void analyse_curvature(Neighborhood<S>& nb, const Mat2<S>& inv_metric, S det_metric) {
  const Mat2<S>& d = nb.curvature;
  nb.gaussian_curvature = (d(0, 0) * d(1, 1) - d(0, 1) * d(1, 0)) / det_metric;  // §1.8

  // The shape operator in an orthonormal tangent frame (e1, e2) is symmetric: with
  // P = E Tᵀ G⁻¹ (rows: e_k in (u,v) coordinates), S = P D Pᵀ. Its eigen-decomposition in the
  // robust atan2 form (formulas.md §12) stays well defined at umbilics, where any
  // direction is principal and θ = 0 picks e1.
  const Vec3<S> e1 = nb.tangents.row(0).normalized();
  const Vec3<S> e2 = nb.normal.cross(e1);
  Mat23<S> e;
  e << e1, e2;
  const Mat2<S> p = e * nb.tangents.transpose() * inv_metric;
  const Mat2<S> shape = p * d * p.transpose();
  const S a = shape(0, 0), c = shape(1, 1), b = (shape(0, 1) + shape(1, 0)) / 2;
  nb.mean_curvature = (a + c) / 2;
  const S r = std::hypot((a - c) / 2, b);
  nb.kappa1 = nb.mean_curvature + r;
  nb.kappa2 = nb.mean_curvature - r;
  const S theta = std::atan2(2 * b, a - c) / 2;
  const S ct = std::cos(theta), st = std::sin(theta);
  nb.direction1 = ct * e1 + st * e2;
  nb.direction2 = nb.normal.cross(nb.direction1);
}

/// True when every field a caller may read is finite.
template <class S>
bool all_finite(const Neighborhood<S>& nb) {
  return nb.position.allFinite() && nb.normal.allFinite() && nb.tangents.allFinite() &&
         nb.hessian[0].allFinite() && nb.hessian[1].allFinite() && nb.hessian[2].allFinite() &&
         nb.metric.allFinite() && nb.curvature.allFinite() &&
         std::isfinite(nb.gaussian_curvature) && std::isfinite(nb.mean_curvature) &&
         std::isfinite(nb.kappa1) && std::isfinite(nb.kappa2) && nb.direction1.allFinite() &&
         nb.direction2.allFinite();
}

/// An invalid neighbourhood: position and uv kept where finite, everything else zero.
template <class S>
Neighborhood<S> invalid(Status why, const Vec3<S>& position, Vec2<S> uv, NormalSource src) {
  Neighborhood<S> nb;
  nb.status = why;
  nb.normal_source = src;
  if (position.allFinite()) nb.position = position;
  if (uv.allFinite()) nb.uv = uv;
  return nb;
}

}  // namespace dgtex::detail
