#include "dgtex/wavefront/specular_footprint.hpp"

#include <limits>

namespace dgtex {

template <class S>
RayDifferentials<S> trace_specular(const RayDifferentials<S>& camera_ray,
                                   std::span<const SpecularEvent<S>> events) {
  RayDifferentials<S> r = camera_ray;
  for (const SpecularEvent<S>& e : events) {
    if (!r.valid()) return r;
    if (!e.hit.valid()) {
      r = RayDifferentials<S>{};
      r.status = e.hit.status;
      return r;
    }
    // A hit behind the ray's origin is not on it: the direct route says behind_eye, and so
    // does this one (advancing by a negative t would flip J's sign and call it ok).
    const S t = (e.hit.position - r.origin).dot(r.direction);
    const S tolerance =
        S(64) * std::numeric_limits<S>::epsilon() * (e.hit.position.norm() + r.origin.norm());
    if (t < -tolerance) return failed<RayDifferentials<S>>(Status::behind_eye);
    r = advance(r, t);  // to the hit (exact when it lies on the ray)
    const Interface<S> s = facing_interface(e.hit, r.direction);
    r = e.kind == SpecularEvent<S>::Kind::reflection ? reflect(r, s)
                                                     : refract(r, s, e.eta_i, e.eta_t);
  }
  return r;
}

template <class S>
TextureJacobian<S> specular_footprint(const RayDifferentials<S>& camera_ray,
                                      std::span<const SpecularEvent<S>> events,
                                      const Neighborhood<S>& target) {
  const RayDifferentials<S> r = trace_specular(camera_ray, events);
  if (!r.valid()) return failed<TextureJacobian<S>>(r.status);
  if (!target.valid()) return failed<TextureJacobian<S>>(target.status);
  return jacobian_at_hit(r, target.position, target.normal, target.tangents);  // §8
}

#define DGTEX_INSTANTIATE(S)                                                                  \
  template TextureJacobian<S> specular_footprint(                                             \
      const RayDifferentials<S>&, std::span<const SpecularEvent<S>>, const Neighborhood<S>&); \
  template RayDifferentials<S> trace_specular(const RayDifferentials<S>&,                     \
                                              std::span<const SpecularEvent<S>>);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
