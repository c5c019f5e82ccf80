// Private: the curvature analysis shared by the parametric and implicit neighbourhoods, so
// that K, H, κ1, κ2 and the principal directions are computed by one kernel.
#pragma once

#include <cmath>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex::detail {

/// K, H, κ1 ≥ κ2 and the κ1 direction v1 in the orthonormal tangent frame e1 = x_u/|x_u|,
/// e2 = n × e1, from D, the metric's g00 = |x_u|² (and its reciprocal) and g01 = x_u·x_v, and
/// det G = |x_u × x_v|² through its reciprocal `inv_det_g` and its root's reciprocal
/// `inv_cross`. (Reciprocals, not divisions: the caller shares them, and in the batched
/// kernel each division is a costly SIMD instruction.)
///
/// In that frame the tangents are the lower triangular L = T Eᵀ = [[|x_u|, 0],
/// [g01/|x_u|, |x_u × x_v|/|x_u|]] (G = L Lᵀ), and the shape operator is the symmetric
/// S = L⁻¹ D L⁻ᵀ = [[a, b], [b, c]], written out in g00, g01 and det G so that nothing here
/// waits for a square root of g00: a = D00/g00, b = (D01 − g01 D00/g00)/|x_u × x_v|,
/// c = (g01² D00/g00 − 2 g01 D01 + g00 D11)/det G. Scalars only: it is inlined into the
/// batched kernel's loop over points, which it must not stop from vectorising.
template <class S>
struct PrincipalCurvatures {
  S gaussian, mean, kappa1, kappa2;
  S v0, v1;  ///< the unit κ1 direction in (e1, e2); at an umbilic (1, 0)
};
template <class S>
[[gnu::always_inline]] inline PrincipalCurvatures<S> principal_curvatures(S d00, S d01, S d11,
                                                                          S g00, S g01, S inv_g00,
                                                                          S inv_det_g,
                                                                          S inv_cross) {
  const S a = d00 * inv_g00;
  const S b = (d01 - g01 * a) * inv_cross;
  const S c = (g01 * g01 * a - 2 * g01 * d01 + g00 * d11) * inv_det_g;
  const Eigen2Scalars<S> eig = symmetric_eigen2_scalars(a, b, c);
  // §1.8 with Lagrange's det G = |x_u × x_v|² (no cancellation).
  return {
      (d00 * d11 - d01 * d01) * inv_det_g, (a + c) / 2, eig.lambda1, eig.lambda2, eig.v0, eig.v1};
}

/// The unit 3-D principal directions from (v0, v1) in the frame e1 = x_u·alpha
/// (alpha = 1/|x_u|), e2 = n × e1: d1 = v0 e1 + v1 e2 and d2 = n × d1 = v0 e2 − v1 e1.
/// Scalars only, for the same reason as principal_curvatures().
template <class S>
[[gnu::always_inline]] inline void principal_directions(const S (&xu)[3], S alpha, const S (&n)[3],
                                                        S v0, S v1, S (&d1)[3], S (&d2)[3]) {
  const S e1[3] = {xu[0] * alpha, xu[1] * alpha, xu[2] * alpha};
  const S e2[3] = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2],
                   n[0] * e1[1] - n[1] * e1[0]};
  for (int c = 0; c < 3; ++c) {
    d1[c] = v0 * e1[c] + v1 * e2[c];
    d2[c] = v0 * e2[c] - v1 * e1[c];  // n × e1 = e2 and n × e2 = −e1
  }
}

/// The curvature fields of `nb` (K, H, κ1, κ2, the directions) from its D and normal; see
/// principal_curvatures() for the arguments. Always inlined: a call boundary would make the
/// kernel store its fields and reload them here.
template <class S>
[[gnu::always_inline]] inline void analyse_curvature(Neighborhood<S>& nb, const Vec3<S>& xu, S g00,
                                                     S g01, S inv_det_g, S inv_cross) {
  const Mat2<S>& d = nb.curvature;
  const S inv_g00 = S(1) / g00;
  const PrincipalCurvatures<S> pc =
      principal_curvatures(d(0, 0), d(0, 1), d(1, 1), g00, g01, inv_g00, inv_det_g, inv_cross);
  nb.gaussian_curvature = pc.gaussian;
  nb.mean_curvature = pc.mean;
  nb.kappa1 = pc.kappa1;
  nb.kappa2 = pc.kappa2;
  const S x[3] = {xu(0), xu(1), xu(2)}, n[3] = {nb.normal(0), nb.normal(1), nb.normal(2)};
  S d1[3], d2[3];
  principal_directions(x, std::sqrt(inv_g00), n, pc.v0, pc.v1, d1, d2);
  nb.direction1 = Vec3<S>(d1[0], d1[1], d1[2]);
  nb.direction2 = Vec3<S>(d2[0], d2[1], d2[2]);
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
