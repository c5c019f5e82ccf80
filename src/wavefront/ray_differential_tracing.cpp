#include "dgtex/wavefront/ray_differential_tracing.hpp"

#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/math/finite.hpp"

namespace dgtex {

namespace {

/// The slid X_h, Dn = X_h W and ∂(d·n) shared by reflection and refraction.
template <class S>
struct AtSurface {
  Mat23<S> xh;
  Mat23<S> dn;
  Eigen::Matrix<S, 2, 1> d_dot_n;
  bool ok;
};

template <class S>
AtSurface<S> at_surface(const RayDifferentials<S>& r, const Interface<S>& s) {
  AtSurface<S> a;
  a.xh = slide_onto_surface(r.dorigin_dij, r.direction, s.normal, &a.ok);
  a.dn = a.xh * s.dndx;
  a.d_dot_n = r.ddirection_dij * s.normal.transpose() + a.dn * r.direction.transpose();
  return a;
}

template <class S>
RayDifferentials<S> finish(RayDifferentials<S> out) {
  if (!all_finite<S>(out.origin, out.direction, out.dorigin_dij, out.ddirection_dij))
    return failed<RayDifferentials<S>>(Status::non_finite_result);
  out.status = Status::ok;
  return out;
}

}  // namespace

template <class S>
RayDifferentials<S> advance(const RayDifferentials<S>& r, S t) {
  if (!std::isfinite(t)) return failed<RayDifferentials<S>>(Status::non_finite_input);
  RayDifferentials<S> out = r;
  out.origin = r.origin + t * r.direction;
  out.dorigin_dij = transfer(r, t);
  // A ray without differentials (the renderer's onward rays) still moves, status kept; a valid
  // one stays valid only while everything is finite.
  return r.valid() ? finish(out) : out;
}

template <class S>
RayDifferentials<S> reflect(const RayDifferentials<S>& r, const Interface<S>& s) {
  if (!r.valid()) return failed<RayDifferentials<S>>(r.status);
  if (!s.valid()) return failed<RayDifferentials<S>>(s.status);
  const AtSurface<S> a = at_surface(r, s);
  if (!a.ok) return failed<RayDifferentials<S>>(Status::edge_on);
  const S dn = r.direction.dot(s.normal);
  RayDifferentials<S> out;
  out.origin = s.position;
  out.direction = reflect_direction(r.direction, s.normal);
  out.dorigin_dij = a.xh;
  out.ddirection_dij = r.ddirection_dij - S(2) * (dn * a.dn + a.d_dot_n * s.normal);
  return finish(out);
}

template <class S>
RayDifferentials<S> refract(const RayDifferentials<S>& r, const Interface<S>& s, S eta_i, S eta_t) {
  if (!(eta_i > S(0)) || !(eta_t > S(0)) || !std::isfinite(eta_i) || !std::isfinite(eta_t))
    return failed<RayDifferentials<S>>(Status::invalid_parameter);  // not "total reflection"
  if (!r.valid()) return failed<RayDifferentials<S>>(r.status);
  if (!s.valid()) return failed<RayDifferentials<S>>(s.status);
  const Refraction<S> t = refract_direction(r.direction, s.normal, eta_i, eta_t);
  if (!t.valid) return failed<RayDifferentials<S>>(Status::total_internal_reflection);
  const AtSurface<S> a = at_surface(r, s);
  if (!a.ok || !(t.cos_t > S(0))) return failed<RayDifferentials<S>>(Status::edge_on);
  const S dn = r.direction.dot(s.normal);
  const Eigen::Matrix<S, 2, 1> dgamma = -(t.mu + t.mu * t.mu * dn / t.cos_t) * a.d_dot_n;
  RayDifferentials<S> out;
  out.origin = s.position;
  out.direction = t.direction;
  out.dorigin_dij = a.xh;
  out.ddirection_dij = t.mu * r.ddirection_dij + t.gamma * a.dn + dgamma * s.normal;
  return finish(out);
}

#define DGTEX_INSTANTIATE(S)                                                             \
  template RayDifferentials<S> advance(const RayDifferentials<S>&, S);                   \
  template RayDifferentials<S> reflect(const RayDifferentials<S>&, const Interface<S>&); \
  template RayDifferentials<S> refract(const RayDifferentials<S>&, const Interface<S>&, S, S);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
