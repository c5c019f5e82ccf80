#include <cmath>
#include <limits>

#include "curvature_analysis.hpp"
#include "dgtex/geometry/implicit_surfaces.hpp"
#include "dgtex/math/orthonormal_frame.hpp"

namespace dgtex {

namespace {

template <class S>
bool gradient_vanishes(const ImplicitDerivatives<S>& d, S gnorm) {
  // Relative to how fast ∇f itself changes across the point's scale: a plain |g| = 0 test
  // would depend on the arbitrary scale of f.
  const S scale = d.hessian.norm() * d.position.norm();
  return !(gnorm > S(16) * std::numeric_limits<S>::epsilon() * scale) || gnorm == S(0);
}

}  // namespace

template <class S>
Neighborhood<S> neighborhood_from_implicit(const ImplicitDerivatives<S>& d) {
  Neighborhood<S> nb;  // every path returns this one object (NRVO)
  nb.normal_source = NormalSource::gradient;
  const Vec2<S> uv = Vec2<S>::Zero();
  if (!all_finite<S>(d.position, d.value, d.gradient, d.hessian)) {
    detail::make_invalid(nb, Status::non_finite_input, d.position, uv);
    return nb;
  }
  const S gnorm = d.gradient.norm();
  if (gradient_vanishes(d, gnorm)) {
    detail::make_invalid(nb, Status::zero_gradient, d.position, uv);
    return nb;
  }

  nb.position = d.position;
  nb.normal = d.gradient / gnorm;  // §1.2
  Vec3<S> e1, e2;
  orthonormal_frame(nb.normal, e1, e2);
  nb.tangents << e1, e2;
  nb.metric = Mat2<S>::Identity();
  // §1.9, row form: κ(dx) = −dx H_f dxᵀ / (|g| dx·dx) for tangent dx, so D = −E H_f Eᵀ / |g|.
  const Mat2<S> dd = -(nb.tangents * d.hessian * nb.tangents.transpose()) / gnorm;
  const S duv = (dd(0, 1) + dd(1, 0)) / 2;
  nb.curvature << dd(0, 0), duv, duv, dd(1, 1);
  nb.hessian[0] = nb.curvature(0, 0) * nb.normal;  // the Monge patch's second derivatives
  nb.hessian[1] = duv * nb.normal;
  nb.hessian[2] = nb.curvature(1, 1) * nb.normal;
  // The tangent frame is orthonormal: g00 = 1, g01 = 0, det G = |e1 × e2|² = 1.
  detail::analyse_curvature(nb, e1, S(1), S(0), S(1), S(1));
  if (!detail::computed_fields_finite(nb))
    detail::make_invalid(nb, Status::non_finite_result, d.position, uv);
  return nb;
}

template <class S>
Vec3<S> implicit_normal_differential(const ImplicitDerivatives<S>& d, const Vec3<S>& dx) {
  const Vec3<S>& g = d.gradient;
  const S gg = g.squaredNorm();
  const Vec3<S> dg = dx * d.hessian;
  return (dg * (gg * Mat3<S>::Identity() - g.transpose() * g)) / (gg * std::sqrt(gg));
}

template <class S>
S implicit_normal_curvature(const ImplicitDerivatives<S>& d, const Vec3<S>& direction, bool* ok) {
  const S gnorm = d.gradient.norm();
  const bool usable = direction.allFinite() && d.gradient.allFinite() && d.hessian.allFinite() &&
                      !gradient_vanishes(d, gnorm);
  if (!usable) {
    if (ok) *ok = false;
    return S(0);
  }
  const Vec3<S> n = d.gradient / gnorm;
  const Vec3<S> dx = direction - direction.dot(n) * n;  // must be tangent (§1.9 flag)
  const S dxdx = dx.squaredNorm();
  if (!(dxdx > S(64) * std::numeric_limits<S>::epsilon() * direction.squaredNorm())) {
    if (ok) *ok = false;
    return S(0);
  }
  if (ok) *ok = true;
  return -(dx * d.hessian * dx.transpose())(0) / (gnorm * dxdx);
}

#define DGTEX_INSTANTIATE(S)                                                                    \
  template Neighborhood<S> neighborhood_from_implicit(const ImplicitDerivatives<S>&);           \
  template Vec3<S> implicit_normal_differential(const ImplicitDerivatives<S>&, const Vec3<S>&); \
  template S implicit_normal_curvature(const ImplicitDerivatives<S>&, const Vec3<S>&, bool*);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
