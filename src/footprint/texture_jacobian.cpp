#include "dgtex/footprint/texture_jacobian.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/projective_map.hpp"
#include "dgtex/math/small_matrix.hpp"

namespace dgtex {

namespace {

/// J = p3·scale·(T M)⁻¹, shared by §7.1 and §7.1.1. Edge-on when T M is singular relative to
/// |T|·|M| (the ray grazes the surface).
template <class S>
TextureJacobian<S> invert_screen_tangents(const Mat23<S>& t, const Mat32<S>& m, S p3,
                                          const Mat2<S>& scale) {
  const Mat2<S> tm = t * m;  // ∂(i,j)/∂(u,v) · p3
  const S det = tm.determinant();
  const S size = t.row(0).norm() * t.row(1).norm() * m.col(0).norm() * m.col(1).norm();
  if (!(std::abs(det) > S(64) * std::numeric_limits<S>::epsilon() * size))
    return failed<TextureJacobian<S>>(Status::edge_on);
  TextureJacobian<S> j;
  j.duv_dij = p3 * scale * adjugate(tm) / det;
  j.status = all_finite<S>(j.duv_dij) ? Status::ok : Status::non_finite_result;
  if (!j.valid()) j.duv_dij.setZero();
  return j;
}

/// p = [x 1]·A, (i, j) = (p0, p1)/p3, and M = A_{0..2,0..1} − A_{0..2,3}·[i j] (§7.1).
template <class S>
std::optional<Status> screen_matrix(const Mat4<S>& a, const Vec3<S>& x, S& p3, Mat32<S>& m) {
  const Vec4<S> p = x.homogeneous() * a;
  p3 = p(3);
  if (!(std::abs(p3) > S(0))) return Status::at_infinity;
  if (p3 < S(0)) return Status::behind_eye;
  const Vec2<S> ij(p(0) / p3, p(1) / p3);
  m = a.template block<3, 2>(0, 0) - a.template block<3, 1>(0, 3) * ij;
  return std::nullopt;
}

}  // namespace

template <class S>
TextureJacobian<S> jacobian_by_tangents(const Mat4<S>& a, const Vec3<S>& x, const Mat23<S>& t) {
  if (!all_finite<S>(a, x, t)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  S p3;
  Mat32<S> m;
  if (const auto why = screen_matrix(a, x, p3, m)) return failed<TextureJacobian<S>>(*why);
  return invert_screen_tangents(t, m, p3, Mat2<S>(Mat2<S>::Identity()));  // §7.1
}

template <class S>
TextureJacobian<S> jacobian_by_tangents_separated(const Mat4<S>& a_prime, const Mat4<S>& d,
                                                  const Vec3<S>& x, const Mat23<S>& t) {
  if (!all_finite<S>(a_prime, d, x, t)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  if (!(d(0, 0) != S(0) && d(1, 1) != S(0))) return failed<TextureJacobian<S>>(Status::singular);
  S p3;  // p3 = [x 1]·A′_{:,3}, unchanged by D
  Mat32<S> m;
  if (const auto why = screen_matrix(a_prime, x, p3, m)) return failed<TextureJacobian<S>>(*why);
  const Mat2<S> scale = Eigen::Matrix<S, 2, 1>(1 / d(0, 0), 1 / d(1, 1)).asDiagonal();
  return invert_screen_tangents(t, m, p3, scale);  // §7.1.1: the ⁻¹ covers (T M_kl) only
}

template <class S>
TextureJacobian<S> jacobian_from_projective_map(const Mat3<S>& m, Vec2<S> ij) {
  if (!all_finite<S>(m, ij)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  const auto p = apply_projective<2, 2>(m, ij);  // §7.2 is §10.4 with n = m = 2
  if (!p.valid()) return failed<TextureJacobian<S>>(p.status);
  TextureJacobian<S> j;
  j.duv_dij = p.jacobian;
  j.status = Status::ok;
  return j;
}

template <class S>
TextureJacobian<S> jacobian_mild_perspective_approximation(const Mat3<S>& m, Vec2<S> ij) {
  if (!all_finite<S>(m, ij)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  const S w = Vec3<S>(ij(0), ij(1), S(1)).dot(m.col(2));
  if (!(std::abs(w) > S(0))) return failed<TextureJacobian<S>>(Status::at_infinity);
  TextureJacobian<S> j;
  j.duv_dij = m.template block<2, 2>(0, 0) / w;
  j.status = Status::ok;
  return j;
}

template <class S>
std::optional<Mat3<S>> projective_map_from_correspondences(
    const std::array<Correspondence<S>, 3>& pts) {
  Mat3<S> screen, tex;
  for (int k = 0; k < 3; ++k) {
    const auto& c = pts[k];
    if (!all_finite<S>(c.ij, c.uv, c.w) || c.w == S(0)) return std::nullopt;
    screen.row(k) << c.ij(0), c.ij(1), S(1);
    tex.row(k) << c.uv(0) / c.w, c.uv(1) / c.w, S(1) / c.w;  // §7.3: the 1/w trick
  }
  const Eigen::FullPivLU<Mat3<S>> lu(screen);
  if (!lu.isInvertible()) return std::nullopt;
  const Mat3<S> m = lu.solve(tex);
  if (!all_finite<S>(m)) return std::nullopt;
  return m;
}

template <class S>
std::vector<TextureJacobian<S>> jacobians_from_correspondences(
    const std::vector<Correspondence<S>>& pts) {
  std::vector<TextureJacobian<S>> out(pts.size());
  if (pts.size() < 3) return out;  // no derivatives
  std::vector<std::size_t> order(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    std::iota(order.begin(), order.end(), std::size_t(0));
    const auto dist = [&](std::size_t a) { return (pts[a].ij - pts[k].ij).squaredNorm(); };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return dist(a) < dist(b) || (dist(a) == dist(b) && a < b);
    });
    // The nearest other point, then the nearest one that makes a proper triangle with the two
    // (sine of the angle at point k ≥ 0.1): on a regular grid the two nearest neighbours are
    // often collinear with the point, which would make the map singular. If none qualifies,
    // the best-conditioned candidate is used.
    std::size_t first = pts.size(), second = pts.size();
    double best_sine = -1;
    for (std::size_t r : order) {
      if (r == k || dist(r) == S(0)) continue;
      if (first == pts.size()) {
        first = r;
        continue;
      }
      const Vec2<S> a = pts[first].ij - pts[k].ij, b = pts[r].ij - pts[k].ij;
      const double sine = std::abs(double(a(0) * b(1) - a(1) * b(0))) / double(a.norm() * b.norm());
      if (sine > best_sine) best_sine = sine, second = r;
      if (sine >= 0.1) break;
    }
    if (second == pts.size()) {
      out[k] = failed<TextureJacobian<S>>(Status::singular);
      continue;
    }
    const auto m = projective_map_from_correspondences<S>({pts[k], pts[first], pts[second]});
    out[k] = m ? jacobian_from_projective_map(*m, pts[k].ij)
               : failed<TextureJacobian<S>>(Status::singular);
  }
  return out;
}

template <class S>
Mat23<S> slide_onto_surface(const Mat23<S>& x, const Vec3<S>& d, const Vec3<S>& n, bool* ok) {
  const S dn = d.dot(n);
  // Grazing: the slide distance (X nᵀ)/(d·n) is unbounded.
  const bool usable =
      std::abs(dn) > S(64) * std::numeric_limits<S>::epsilon() * d.norm() * n.norm();
  if (!usable) {
    if (ok) *ok = false;
    return Mat23<S>::Zero();
  }
  const Mat23<S> slid = x - (x * n.transpose()) * (d / dn);  // outer product (2×1)(1×3)
  const bool finite = all_finite<S>(slid);  // (a non-finite X, d or n, or an overflow)
  if (ok) *ok = finite;
  return finite ? slid : Mat23<S>::Zero();
}

template <class S>
TextureJacobian<S> jacobian_from_surface_differentials(const Mat23<S>& xh, const Mat23<S>& t) {
  if (!all_finite<S>(xh, t)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  const Vec3<S> cross = t.row(0).cross(t.row(1));
  const S det_g = cross.squaredNorm();  // Lagrange
  if (!(det_g > S(64) * std::numeric_limits<S>::epsilon() * t.row(0).squaredNorm() *
                    t.row(1).squaredNorm()))
    return failed<TextureJacobian<S>>(Status::degenerate_tangents);
  const Mat2<S> g = t * t.transpose();
  TextureJacobian<S> j;
  j.duv_dij = xh * t.transpose() * adjugate(g) / det_g;  // §8: J = X_h Tᵀ G⁻¹
  j.status = all_finite<S>(j.duv_dij) ? Status::ok : Status::non_finite_result;
  if (!j.valid()) j.duv_dij.setZero();
  return j;
}

template <class S>
SolidTextureJacobian<S> solid_jacobian_from_surface_differentials(const Mat23<S>& xh,
                                                                  const Mat3<S>& dxyz_duvw) {
  SolidTextureJacobian<S> j;
  if (!all_finite<S>(xh, dxyz_duvw)) {
    j.status = Status::non_finite_input;
    return j;
  }
  const Eigen::FullPivLU<Mat3<S>> lu(dxyz_duvw);
  if (!lu.isInvertible()) {
    j.status = Status::singular;
    return j;
  }
  j.duvw_dij = xh * lu.inverse();  // §8: ∂(u,v,w)/∂(i,j) = X_h (∂(x,y,z)/∂(u,v,w))⁻¹
  j.status = all_finite<S>(j.duvw_dij) ? Status::ok : Status::non_finite_result;
  return j;
}

#define DGTEX_INSTANTIATE(S)                                                                    \
  template TextureJacobian<S> jacobian_by_tangents(const Mat4<S>&, const Vec3<S>&,              \
                                                   const Mat23<S>&);                            \
  template TextureJacobian<S> jacobian_by_tangents_separated(const Mat4<S>&, const Mat4<S>&,    \
                                                             const Vec3<S>&, const Mat23<S>&);  \
  template TextureJacobian<S> jacobian_from_projective_map(const Mat3<S>&, Vec2<S>);            \
  template TextureJacobian<S> jacobian_mild_perspective_approximation(const Mat3<S>&, Vec2<S>); \
  template std::optional<Mat3<S>> projective_map_from_correspondences(                          \
      const std::array<Correspondence<S>, 3>&);                                                 \
  template std::vector<TextureJacobian<S>> jacobians_from_correspondences(                      \
      const std::vector<Correspondence<S>>&);                                                   \
  template Mat23<S> slide_onto_surface(const Mat23<S>&, const Vec3<S>&, const Vec3<S>&, bool*); \
  template TextureJacobian<S> jacobian_from_surface_differentials(const Mat23<S>&,              \
                                                                  const Mat23<S>&);             \
  template SolidTextureJacobian<S> solid_jacobian_from_surface_differentials(const Mat23<S>&,   \
                                                                             const Mat3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
