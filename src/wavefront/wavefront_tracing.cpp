#include "dgtex/wavefront/wavefront_tracing.hpp"

#include <cmath>
#include <limits>

#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/small_matrix.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

namespace {

template <class S>
Mat2<S> symmetric(const Mat2<S>& m) {
  return (m + m.transpose()) / 2;
}

/// The common frame u′ and the incident Q rotated into (u′, d × u′).
template <class S>
struct CommonFrame {
  Vec3<S> u;
  Mat2<S> q;
  Mat2<S> d_surface;  ///< D′ = −E W Eᵀ, E = [u′; u′ × n_s]
};

/// The common frame of the event whose outgoing direction is `out`. u′ = (d × n)/|d × n| is
/// ⊥ `out` (which lies in the plane of d and n) only to about ε/|d × n|, so d × n is first
/// made ⊥ `out` (one dot product ahead of the normalisation it needs anyway): near normal
/// incidence the outgoing frame was otherwise off orthogonal by 4e-14 at |d × n| = 1e-3,
/// 2e-9 at 1e-9 and 2e-5 at 1e-12 (WavefrontTracing.FrameStaysOrthonormal…). Its error
/// against d only enters Q′ at second order (R sees u′'s part ⊥ d).
template <class S>
CommonFrame<S> common_frame(const Wavefront<S>& w, const Interface<S>& s, const Vec3<S>& out) {
  CommonFrame<S> f;
  Vec3<S> c = w.direction.cross(s.normal);
  c -= c.dot(out) * out;
  const S len = c.norm();
  // Normal incidence: every u′ ⊥ d is common; keep the wavefront's own e1.
  f.u = len > S(64) * std::numeric_limits<S>::epsilon() ? Vec3<S>(c / len) : w.e1;
  const Vec3<S> v = w.direction.cross(f.u);  // v_i′ = n_i × u′
  Mat2<S> r;
  r << f.u.dot(w.e1), f.u.dot(w.e2), v.dot(w.e1), v.dot(w.e2);
  f.q = r * w.q * r.transpose();  // Q′ = R Q Rᵀ
  Mat23<S> e;
  e << f.u, f.u.cross(s.normal);
  f.d_surface = symmetric<S>(-(e * s.dndx * e.transpose()));
  return f;
}

template <class S>
Wavefront<S> finish(Wavefront<S> w) {
  if (!all_finite<S>(w.position, w.direction, w.e1, w.e2, w.q))
    return failed<Wavefront<S>>(Status::non_finite_result);
  w.status = Status::ok;
  return w;
}

}  // namespace

template <class S>
Wavefront<S> wavefront_from_differentials(const RayDifferentials<S>& r) {
  const WavefrontCurvature<S> c = wavefront_curvature(r);
  if (!c.valid()) return failed<Wavefront<S>>(c.status);
  Wavefront<S> w;
  w.position = r.origin;
  w.direction = r.direction;
  w.e1 = c.e1;
  w.e2 = c.e2;
  w.q = symmetric<S>(c.q);
  return finish(w);
}

template <class S>
Wavefront<S> transfer(const Wavefront<S>& w, S distance) {
  if (!w.valid()) return failed<Wavefront<S>>(w.status);
  const Mat2<S> m = Mat2<S>::Identity() - distance * w.q;
  // A focus: I − dQ singular (to rounding, relative to its terms).
  const S det = m.determinant();
  const S scale = std::max(S(1), std::abs(distance) * w.q.norm());
  if (!(std::abs(det) > S(64) * std::numeric_limits<S>::epsilon() * scale * scale))
    return failed<Wavefront<S>>(Status::focus);
  Wavefront<S> out = w;
  out.position = w.position + distance * w.direction;
  out.q = symmetric<S>(Mat2<S>(w.q * adjugate(m) / det));  // Q (I − dQ)⁻¹
  return finish(out);
}

// reflect() and refract() are flattened: left to GCC's inlining budget, the common frame, the
// 2×2 products or the finiteness check went out of line at the slightest change, returning
// small Eigen matrices through memory (failed store forwarding).
template <class S>
[[gnu::flatten]] Wavefront<S> reflect(const Wavefront<S>& w, const Interface<S>& s) {
  if (!w.valid()) return failed<Wavefront<S>>(w.status);
  if (!s.valid()) return failed<Wavefront<S>>(s.status);
  const S cos_i = -w.direction.dot(s.normal);
  if (!(cos_i > S(64) * std::numeric_limits<S>::epsilon()))
    return failed<Wavefront<S>>(Status::edge_on);
  Wavefront<S> out;
  out.position = s.position;
  out.direction = reflect_direction(w.direction, s.normal);
  const CommonFrame<S> f = common_frame(w, s, out.direction);
  const Mat2<S> ci = Eigen::Matrix<S, 2, 1>(S(1), cos_i).asDiagonal();
  const Mat2<S> cr_inv = Eigen::Matrix<S, 2, 1>(S(1), S(-1) / cos_i).asDiagonal();
  out.e1 = f.u;
  out.e2 = out.direction.cross(f.u);  // v_r′ = n_r × u′
  out.q = symmetric<S>(Mat2<S>(cr_inv * (ci * f.q * ci + S(2) * cos_i * f.d_surface) * cr_inv));
  return finish(out);
}

template <class S>
[[gnu::flatten]] Wavefront<S> refract(const Wavefront<S>& w, const Interface<S>& s, S eta_i,
                                      S eta_t) {
  if (!w.valid()) return failed<Wavefront<S>>(w.status);
  if (!s.valid()) return failed<Wavefront<S>>(s.status);
  const Refraction<S> t = refract_direction(w.direction, s.normal, eta_i, eta_t);
  if (!t.valid) return failed<Wavefront<S>>(Status::total_internal_reflection);
  if (!(t.cos_i > S(64) * std::numeric_limits<S>::epsilon() && t.cos_t > S(0)))
    return failed<Wavefront<S>>(Status::edge_on);
  const CommonFrame<S> f = common_frame(w, s, t.direction);
  const Mat2<S> ci = Eigen::Matrix<S, 2, 1>(S(1), t.cos_i).asDiagonal();
  const Mat2<S> ct_inv = Eigen::Matrix<S, 2, 1>(S(1), S(1) / t.cos_t).asDiagonal();
  Wavefront<S> out;
  out.position = s.position;
  out.direction = t.direction;
  out.e1 = f.u;
  out.e2 = out.direction.cross(f.u);  // v_t′ = n_t × u′
  out.q = symmetric<S>(Mat2<S>(ct_inv * (t.mu * ci * f.q * ci + t.gamma * f.d_surface) * ct_inv));
  return finish(out);
}

namespace {

/// The outgoing bundle of an event whose outgoing wavefront is `w`: X_h (r's position
/// differentials slid onto the surface) and D = −(X_h Fᵀ) Q F.
template <class S>
RayDifferentials<S> bundle_of(const RayDifferentials<S>& r, const Interface<S>& s,
                              const Wavefront<S>& w) {
  if (!w.valid()) return failed<RayDifferentials<S>>(w.status);
  bool ok = false;
  const Mat23<S> xh = slide_onto_surface(r.dorigin_dij, r.direction, s.normal, &ok);
  if (!ok) return failed<RayDifferentials<S>>(Status::edge_on);
  Mat23<S> f;
  f << w.e1, w.e2;
  RayDifferentials<S> out;
  out.origin = s.position;
  out.direction = w.direction;
  out.dorigin_dij = xh;
  out.ddirection_dij = -(Mat2<S>(xh * f.transpose()) * w.q) * f;
  if (!all_finite<S>(out.origin, out.direction, out.dorigin_dij, out.ddirection_dij))
    return failed<RayDifferentials<S>>(Status::non_finite_result);
  out.status = Status::ok;
  return out;
}

/// r's wavefront at the interface (its Q, placed at the hit).
template <class S>
Wavefront<S> incident_wavefront(const RayDifferentials<S>& r, const Interface<S>& s) {
  Wavefront<S> w = wavefront_from_differentials(r);
  w.position = s.position;
  return w;
}

}  // namespace

template <class S>
RayDifferentials<S> reflect_by_wavefront(const RayDifferentials<S>& r, const Interface<S>& s) {
  if (!r.valid()) return failed<RayDifferentials<S>>(r.status);
  if (!s.valid()) return failed<RayDifferentials<S>>(s.status);
  return bundle_of(r, s, reflect(incident_wavefront(r, s), s));
}

template <class S>
RayDifferentials<S> refract_by_wavefront(const RayDifferentials<S>& r, const Interface<S>& s,
                                         S eta_i, S eta_t) {
  if (!(eta_i > S(0)) || !(eta_t > S(0)) || !std::isfinite(eta_i) || !std::isfinite(eta_t))
    return failed<RayDifferentials<S>>(Status::invalid_parameter);
  if (!r.valid()) return failed<RayDifferentials<S>>(r.status);
  if (!s.valid()) return failed<RayDifferentials<S>>(s.status);
  return bundle_of(r, s, refract(incident_wavefront(r, s), s, eta_i, eta_t));
}

template <class S>
WavefrontAxes<S> principal_axes(const Wavefront<S>& w) {
  const SymmetricEigen2<S> e = symmetric_eigen2(w.q(0, 0), (w.q(0, 1) + w.q(1, 0)) / 2, w.q(1, 1));
  WavefrontAxes<S> a;
  a.kappa1 = e.lambda1;
  a.kappa2 = e.lambda2;
  a.axis1 = e.v1(0) * w.e1 + e.v1(1) * w.e2;
  a.axis2 = w.direction.cross(a.axis1);
  return a;
}

#define DGTEX_INSTANTIATE(S)                                                      \
  template Wavefront<S> wavefront_from_differentials(const RayDifferentials<S>&); \
  template RayDifferentials<S> reflect_by_wavefront(const RayDifferentials<S>&,   \
                                                    const Interface<S>&);         \
  template RayDifferentials<S> refract_by_wavefront(const RayDifferentials<S>&,   \
                                                    const Interface<S>&, S, S);   \
  template Wavefront<S> transfer(const Wavefront<S>&, S);                         \
  template Wavefront<S> reflect(const Wavefront<S>&, const Interface<S>&);        \
  template Wavefront<S> refract(const Wavefront<S>&, const Interface<S>&, S, S);  \
  template WavefrontAxes<S> principal_axes(const Wavefront<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
