#include "dgtex/wavefront/ray_cone.hpp"

#include <cmath>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/orthonormal_frame.hpp"

namespace dgtex {

namespace {

template <class S>
RayCone<S> finish(S width, S spread) {
  if (!std::isfinite(width) || !std::isfinite(spread))
    return failed<RayCone<S>>(Status::non_finite_result);
  return {width, spread, Status::ok};
}

/// H⁺: the mean of the facing normal's rate of turn over the tangent plane.
template <class S>
S mean_normal_curvature(const Interface<S>& s) {
  return (s.dndx.trace() - (s.normal * s.dndx * s.normal.transpose())(0)) / S(2);
}

}  // namespace

template <class S>
RayCone<S> camera_ray_cone(const Camera<S>& camera) {
  const RayDifferentials<S> r =
      camera_ray_differentials(camera, Vec2<S>(S(camera.width) / 2, S(camera.height) / 2));
  if (!r.valid()) return failed<RayCone<S>>(r.status);
  const auto mean = [](const Mat23<S>& m) { return std::sqrt(m.row(0).norm() * m.row(1).norm()); };
  return finish(mean(r.dorigin_dij), mean(r.ddirection_dij));
}

template <class S>
RayCone<S> transfer(const RayCone<S>& c, S t) {
  if (!std::isfinite(t)) return failed<RayCone<S>>(Status::non_finite_input);
  if (!c.valid()) return c;
  return finish(c.width + c.spread * t, c.spread);
}

template <class S>
RayCone<S> reflect(const RayCone<S>& c, const Interface<S>& s, const Vec3<S>& direction) {
  if (!c.valid()) return c;
  if (!s.valid()) return failed<RayCone<S>>(s.status);
  if (!(direction.dot(s.normal) < S(0))) return failed<RayCone<S>>(Status::edge_on);
  return finish(c.width, c.spread + S(2) * mean_normal_curvature(s) * c.width);
}

template <class S>
RayCone<S> refract(const RayCone<S>& c, const Interface<S>& s, const Vec3<S>& direction, S eta_i,
                   S eta_t) {
  if (!(eta_i > S(0)) || !(eta_t > S(0)) || !std::isfinite(eta_i) || !std::isfinite(eta_t))
    return failed<RayCone<S>>(Status::invalid_parameter);
  if (!c.valid()) return c;
  if (!s.valid()) return failed<RayCone<S>>(s.status);
  const Refraction<S> t = refract_direction(direction, s.normal, eta_i, eta_t);
  if (!t.valid) return failed<RayCone<S>>(Status::total_internal_reflection);
  if (!(t.cos_i > S(0)) || !(t.cos_t > S(0))) return failed<RayCone<S>>(Status::edge_on);
  const S ratio = std::sqrt(t.cos_t / t.cos_i);
  return finish(c.width * ratio, t.mu / ratio * c.spread + (t.mu * t.cos_i - t.cos_t) *
                                                               mean_normal_curvature(s) * c.width /
                                                               std::sqrt(t.cos_i * t.cos_t));
}

template <class S>
RayDifferentials<S> cone_differentials(const RayCone<S>& c, const Vec3<S>& x, const Vec3<S>& d) {
  RayDifferentials<S> r;
  r.origin = x;
  r.direction = d;
  r.status = c.status;
  if (!c.valid()) return r;
  if (!all_finite<S>(x, d) || !(d.squaredNorm() > S(0))) {
    r.status = Status::non_finite_input;
    return r;
  }
  Vec3<S> e1, e2;
  orthonormal_frame(d, e1, e2);
  const S w = std::abs(c.width);
  r.dorigin_dij.row(0) = w * e1;
  r.dorigin_dij.row(1) = w * e2;
  r.ddirection_dij.row(0) = c.spread * e1;
  r.ddirection_dij.row(1) = c.spread * e2;
  return r;
}

template <class S>
TextureJacobian<S> isotropic_cone_jacobian(const TextureJacobian<S>& j, const Vec3<S>& direction,
                                           const Vec3<S>& normal) {
  if (!j.valid()) return j;
  const S cos = std::abs(direction.dot(normal));
  TextureJacobian<S> out;
  if (!(cos > S(0))) {
    out.status = Status::edge_on;
    return out;
  }
  const S rho = std::sqrt(std::abs(j.duv_dij.determinant()) / cos);
  if (!std::isfinite(rho)) {
    out.status = Status::non_finite_result;
    return out;
  }
  out.duv_dij = rho * Mat2<S>::Identity();
  out.status = Status::ok;
  return out;
}

#define DGTEX_INSTANTIATE(S)                                                                     \
  template RayCone<S> camera_ray_cone(const Camera<S>&);                                         \
  template RayCone<S> transfer(const RayCone<S>&, S);                                            \
  template RayCone<S> reflect(const RayCone<S>&, const Interface<S>&, const Vec3<S>&);           \
  template RayCone<S> refract(const RayCone<S>&, const Interface<S>&, const Vec3<S>&, S, S);     \
  template RayDifferentials<S> cone_differentials(const RayCone<S>&, const Vec3<S>&,             \
                                                  const Vec3<S>&);                               \
  template TextureJacobian<S> isotropic_cone_jacobian(const TextureJacobian<S>&, const Vec3<S>&, \
                                                      const Vec3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
