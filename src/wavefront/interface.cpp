#include "dgtex/wavefront/interface.hpp"

#include <cmath>

namespace dgtex {

template <class S>
Interface<S> facing_interface(const Neighborhood<S>& nb, const Vec3<S>& d) {
  Interface<S> s;
  if (!nb.valid()) {
    s.status = nb.status;
    return s;
  }
  return facing_interface(nb.position, nb.normal, normal_gradient(nb), d);
}

template <class S>
Interface<S> facing_interface(const Vec3<S>& position, const Vec3<S>& normal, const Mat3<S>& dndx,
                              const Vec3<S>& d) {
  Interface<S> s;
  s.position = position;
  s.normal = normal;
  s.dndx = dndx;
  if (!position.allFinite() || !normal.allFinite() || !dndx.allFinite()) {
    s.status = Status::non_finite_input;  // valid means finite
    return s;
  }
  const S dn = d.dot(normal);
  if (dn > S(0)) s.normal = -s.normal, s.dndx = -s.dndx;
  s.status = dn == S(0) || !std::isfinite(dn) ? Status::edge_on : Status::ok;
  return s;
}

template <class S>
Refraction<S> refract_direction(const Vec3<S>& d, const Vec3<S>& n, S eta_i, S eta_t) {
  Refraction<S> r;
  r.mu = eta_i / eta_t;
  r.cos_i = -d.dot(n);
  const S radicand = S(1) + r.mu * r.mu * (r.cos_i * r.cos_i - S(1));
  if (!(radicand >= S(0))) return r;  // total internal reflection
  r.cos_t = std::sqrt(radicand);
  r.gamma = r.mu * r.cos_i - r.cos_t;  // §12 with μ and γ restored
  r.direction = r.mu * d + r.gamma * n;
  r.valid = true;
  return r;
}

#define DGTEX_INSTANTIATE(S)                                                             \
  template Interface<S> facing_interface(const Neighborhood<S>&, const Vec3<S>&);        \
  template Interface<S> facing_interface(const Vec3<S>&, const Vec3<S>&, const Mat3<S>&, \
                                         const Vec3<S>&);                                \
  template Refraction<S> refract_direction(const Vec3<S>&, const Vec3<S>&, S, S);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
