#include "dgtex/geometry/neighborhood.hpp"

#include <limits>

#include "curvature_analysis.hpp"
#include "dgtex/math/small_matrix.hpp"

namespace dgtex {

namespace {

/// The slow paths' question: was it an input that was not finite?
template <class S>
bool inputs_finite(const SurfaceDerivatives<S>& d, Vec2<S> uv) {
  return all_finite<S>(uv, d.position, d.dpdu, d.dpdv, d.d2pdu2, d.d2pdudv, d.d2pdv2);
}

}  // namespace

template <class S>
Neighborhood<S> neighborhood_from_derivatives(const SurfaceDerivatives<S>& d, Vec2<S> uv) {
  Neighborhood<S> nb;  // every path returns this one object (NRVO: no 200–400-byte copies)
  nb.normal_source = NormalSource::tangent_cross;
  // Nothing is checked up front: a non-finite input reaches |x_u × x_v| or D and fails one of
  // the two checks below, and only then does the slow path find out which input it was. The
  // kernel is latency-bound (square roots and divisions in a chain), so the independent
  // square roots and reciprocals are issued together rather than one after another.
  const Vec3<S> cross = d.dpdu.cross(d.dpdv);
  const S det_g = cross.squaredNorm();  // §1.6 with Lagrange: det G = |x_u × x_v|²
  const S g00 = d.dpdu.squaredNorm(), g11 = d.dpdv.squaredNorm(), g01 = d.dpdu.dot(d.dpdv);
  const S scale = std::max(g00, g11);
  const S cross_len = std::sqrt(det_g);
  const S inv_det_g = S(1) / det_g;  // in parallel with the square root, not after it
  const S inv_cross = cross_len * inv_det_g;
  // §1.2. Degenerate when |x_u × x_v| is rounding noise against the longer tangent: this
  // catches poles (one tangent → 0) as well as collapsed or parallel tangents.
  if (!(cross_len > S(16) * std::numeric_limits<S>::epsilon() * scale) ||
      !(scale < std::numeric_limits<S>::infinity())) {
    const Status why = !inputs_finite(d, uv) ? Status::non_finite_input
                       : !std::isfinite(cross_len) || !std::isfinite(scale)
                           ? Status::non_finite_result
                           : Status::degenerate_tangents;
    detail::make_invalid(nb, why, d.position, uv);
    return nb;
  }

  nb.position = d.position;
  nb.uv = uv;
  nb.normal = cross * inv_cross;
  nb.tangents << d.dpdu, d.dpdv;  // §1.4
  nb.hessian[0] = d.d2pdu2;       // §1.5
  nb.hessian[1] = d.d2pdudv;
  nb.hessian[2] = d.d2pdv2;
  nb.metric << g00, g01, g01, g11;  // §1.6, G = T Tᵀ
  // §1.7, D = n·H (D_vu = D_uv), from the unnormalized cross product so that it does not wait
  // for the square root.
  const S duv = cross.dot(d.d2pdudv) * inv_cross;
  nb.curvature << cross.dot(d.d2pdu2) * inv_cross, duv, duv, cross.dot(d.d2pdv2) * inv_cross;
  detail::analyse_curvature(nb, d.dpdu, g00, g01, inv_det_g, inv_cross);

  if (!detail::computed_fields_finite(nb)) {
    detail::make_invalid(
        nb, inputs_finite(d, uv) ? Status::non_finite_result : Status::non_finite_input, d.position,
        uv);
  }
  return nb;
}

template <class S>
Neighborhood<S> flip_orientation(const Neighborhood<S>& nb) {
  Neighborhood<S> f = nb;
  if (!nb.valid()) return f;
  f.normal = -nb.normal;
  f.curvature = -nb.curvature;
  f.mean_curvature = -nb.mean_curvature;
  f.kappa1 = -nb.kappa2;
  f.kappa2 = -nb.kappa1;
  // Keep (direction1, direction2, n) right-handed: d1' = d2, d2' = n' × d1' = d1.
  f.direction1 = nb.direction2;
  f.direction2 = nb.direction1;
  f.flipped = !nb.flipped;
  return f;
}

template <class S>
Vec2<S> parameter_direction(const Neighborhood<S>& nb, const Vec3<S>& direction3d) {
  const Vec3<S> cross = nb.tangents.row(0).cross(nb.tangents.row(1));
  const Mat2<S> inv_metric = adjugate(nb.metric) / cross.squaredNorm();
  return direction3d * nb.tangents.transpose() * inv_metric;
}

template <class S>
Mat23<S> normal_derivatives(const Neighborhood<S>& nb) {
  const Vec3<S> cross = nb.tangents.row(0).cross(nb.tangents.row(1));
  const Mat2<S> inv_metric = adjugate(nb.metric) / cross.squaredNorm();
  return -nb.curvature * inv_metric * nb.tangents;
}

#define DGTEX_INSTANTIATE(S)                                                                     \
  template Neighborhood<S> neighborhood_from_derivatives(const SurfaceDerivatives<S>&, Vec2<S>); \
  template Neighborhood<S> flip_orientation(const Neighborhood<S>&);                             \
  template Vec2<S> parameter_direction(const Neighborhood<S>&, const Vec3<S>&);                  \
  template Mat23<S> normal_derivatives(const Neighborhood<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
