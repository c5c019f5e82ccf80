// Private: the curvature analysis shared by the parametric and implicit neighbourhoods, so
// that K, H, κ1, κ2 and the principal directions are computed by one kernel.
#pragma once

#include <cmath>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex::detail {

/// K, H, κ1 ≥ κ2 and the principal directions from the tangent x_u, the unit normal n, the
/// metric's g00 = |x_u|² and g01 = x_u·x_v, det G = |x_u × x_v|² through its reciprocal
/// `inv_det_g` and its root's reciprocal `inv_cross` = 1/|x_u × x_v|, and D.
///
/// In the orthonormal tangent frame e1 = x_u/|x_u|, e2 = n × e1 the tangents are the lower
/// triangular L = T Eᵀ = [[|x_u|, 0], [g01/|x_u|, |x_u × x_v|/|x_u|]] (G = L Lᵀ), and the shape
/// operator is the symmetric S = L⁻¹ D L⁻ᵀ = [[a, b], [b, c]], written out below in g00, g01 and
/// det G so that only the directions wait for a square root of g00: a = D00/g00,
/// b = (D01 − g01 D00/g00)/|x_u × x_v|, c = (g01² D00/g00 − 2 g01 D01 + g00 D11)/det G.
/// Always inlined: a call boundary would make the kernel store its fields and reload them here.
template <class S>
[[gnu::always_inline]] inline void analyse_curvature(Neighborhood<S>& nb, const Vec3<S>& xu, S g00,
                                                     S g01, S inv_det_g, S inv_cross) {
  const Mat2<S>& d = nb.curvature;
  const S inv_g00 = S(1) / g00;
  const S alpha = std::sqrt(inv_g00);  // 1/|x_u|
  // §1.8 with Lagrange's det G = |x_u × x_v|² (no cancellation).
  nb.gaussian_curvature = (d(0, 0) * d(1, 1) - d(0, 1) * d(1, 0)) * inv_det_g;
  const S d00_g = d(0, 0) * inv_g00;
  const S a = d00_g;
  const S b = (d(0, 1) - g01 * d00_g) * inv_cross;
  const S c = (g01 * g01 * d00_g - 2 * g01 * d(0, 1) + g00 * d(1, 1)) * inv_det_g;
  const SymmetricEigen2<S> eig = symmetric_eigen2(a, b, c);
  nb.mean_curvature = (a + c) / 2;
  nb.kappa1 = eig.lambda1;
  nb.kappa2 = eig.lambda2;
  const Vec3<S> e1 = xu * alpha;
  const Vec3<S> e2 = nb.normal.cross(e1);
  const Vec2<S>& w = eig.v1;  // at an umbilic, e1
  nb.direction1 = w(0) * e1 + w(1) * e2;
  nb.direction2 = w(0) * e2 - w(1) * e1;  // n × direction1, as n × e1 = e2 and n × e2 = −e1
}

/// True when every field that the inputs do not already vouch for is finite: position and uv
/// are copies, and every other input reaches D or |x_u × x_v|, so a non-finite input shows up
/// here too (the caller then finds out which, on the slow path).
template <class S>
bool computed_fields_finite(const Neighborhood<S>& nb) {
  return all_finite<S>(nb.position, nb.uv, nb.curvature(0, 0), nb.curvature(0, 1),
                       nb.curvature(1, 1), nb.gaussian_curvature, nb.mean_curvature, nb.kappa1,
                       nb.kappa2, nb.direction1);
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
