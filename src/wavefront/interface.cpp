#include "dgtex/wavefront/interface.hpp"

#include <cmath>

#include "dgtex/math/small_matrix.hpp"

namespace dgtex {

template <class S>
Interface<S> facing_interface(const Neighborhood<S>& nb, const Vec3<S>& d) {
  Interface<S> s;
  if (!nb.valid()) {
    s.status = nb.status;
    return s;
  }
  const Vec3<S> cross = nb.tangents.row(0).cross(nb.tangents.row(1));
  const Mat2<S> inv_g = adjugate(nb.metric) / cross.squaredNorm();
  const Mat23<S> g_t = inv_g * nb.tangents;          // G⁻¹ T
  s.dndx = -(g_t.transpose() * nb.curvature * g_t);  // W = −Tᵀ G⁻¹ D G⁻¹ T
  s.position = nb.position;
  s.normal = nb.normal;
  const S dn = d.dot(s.normal);
  if (dn > S(0)) s.normal = -s.normal, s.dndx = -s.dndx;
  s.status = dn == S(0) ? Status::edge_on : Status::ok;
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

#define DGTEX_INSTANTIATE(S)                                                      \
  template Interface<S> facing_interface(const Neighborhood<S>&, const Vec3<S>&); \
  template Refraction<S> refract_direction(const Vec3<S>&, const Vec3<S>&, S, S);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
