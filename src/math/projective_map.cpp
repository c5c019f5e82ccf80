#include "dgtex/math/projective_map.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace dgtex {

namespace {

template <class S>
S cross2(const Vec2<S>& a, const Vec2<S>& b) {
  return a(0) * b(1) - a(1) * b(0);
}

}  // namespace

template <class S>
std::optional<Mat3<S>> square_to_quad(const std::array<Vec2<S>, 4>& q) {
  for (const auto& p : q)
    if (!all_finite<S>(p)) return std::nullopt;
  const Vec2<S> d01 = q[0] - q[1], d32 = q[3] - q[2], d12 = q[1] - q[2], d03 = q[0] - q[3];
  const S den = cross2(d12, d32);
  const S size = d12.norm() * d32.norm();
  if (!(std::abs(den) > S(64) * std::numeric_limits<S>::epsilon() * size)) return std::nullopt;
  const S g = cross2(d01, d32) / den, h = cross2(d12, d03) / den;  // §10.1, cross-product form
  Mat3<S> r;
  r << q[1](0) - q[0](0) + g * q[1](0), q[1](1) - q[0](1) + g * q[1](1), g,  //
      q[3](0) - q[0](0) + h * q[3](0), q[3](1) - q[0](1) + h * q[3](1), h,   //
      q[0](0), q[0](1), S(1);
  return r;
}

template <class S>
std::optional<Mat3<S>> quad_to_square(const std::array<Vec2<S>, 4>& q) {
  const auto r = square_to_quad(q);
  if (!r) return std::nullopt;
  return adjugate(*r);
}

template <class S>
std::optional<Mat3<S>> quad_to_quad(const std::array<Vec2<S>, 4>& from,
                                    const std::array<Vec2<S>, 4>& to) {
  const auto a = quad_to_square(from);
  const auto b = square_to_quad(to);
  if (!a || !b) return std::nullopt;
  return Mat3<S>(*a * *b);  // §10.1: R = R_x^adj R_u
}

template <class S>
std::optional<Eigen::Matrix<S, 3, 4>> affine_2d_to_3d(const std::array<Vec2<S>, 3>& uv,
                                                      const std::array<Vec3<S>, 3>& p) {
  Mat3<S> u, x;
  for (int k = 0; k < 3; ++k) {
    u.row(k) << uv[k](0), uv[k](1), S(1);
    x.row(k) = p[k];
  }
  if (!all_finite<S>(u, x)) return std::nullopt;
  const Eigen::FullPivLU<Mat3<S>> lu(u);
  if (!lu.isInvertible()) return std::nullopt;
  Eigen::Matrix<S, 3, 4> r;
  r << lu.solve(x), Eigen::Matrix<S, 3, 1>(0, 0, 1);  // embed: [x y z 1] = [u v 1]·[R | e3]
  return r;
}

template <class S>
std::optional<Eigen::Matrix<S, 3, 4>> square_to_quad_3d(const std::array<Vec3<S>, 4>& p) {
  for (const auto& x : p)
    if (!all_finite<S>(x)) return std::nullopt;
  // §10.2: v_a = p_a − p0; solve v2 = α v1 + β v3 by least squares (Gram system).
  const Vec3<S> v1 = p[1] - p[0], v2 = p[2] - p[0], v3 = p[3] - p[0];
  const S d11 = v1.dot(v1), d12 = v1.dot(v2), d13 = v1.dot(v3), d32 = v3.dot(v2), d33 = v3.dot(v3);
  const S d = d11 * d33 - d13 * d13;
  if (!(d > S(64) * std::numeric_limits<S>::epsilon() * d11 * d33)) return std::nullopt;
  const S rn = d12 * d33 - d13 * d32, sn = d11 * d32 - d12 * d13;
  const S den = rn + sn - d;
  if (!(std::abs(den) > S(64) * std::numeric_limits<S>::epsilon() * d)) return std::nullopt;
  const S g = (d - sn) / den, h = (d - rn) / den;
  Eigen::Matrix<S, 3, 4> r;
  r << p[1] - p[0] + g * p[1], g, p[3] - p[0] + h * p[3], h, p[0], S(1);
  return r;
}

template <class S>
std::optional<Mat4<S>> cube_to_frustum(const std::array<Vec3<S>, 5>& p) {
  for (const auto& x : p)
    if (!all_finite<S>(x)) return std::nullopt;
  // §10.3: [p4 − p1 | p4 − p2 | p4 − p3]·(f, g, h)ᵀ = p1 + p2 + p3 − p4 − 2 p0, by Cramer.
  const Vec3<S> a = p[4] - p[1], b = p[4] - p[2], c = p[4] - p[3];
  const Vec3<S> rhs = p[1] + p[2] + p[3] - p[4] - S(2) * p[0];
  const S det = a.dot(b.cross(c));
  if (!(std::abs(det) > S(64) * std::numeric_limits<S>::epsilon() * a.norm() * b.norm() * c.norm()))
    return std::nullopt;
  const S f = rhs.dot(b.cross(c)) / det, g = rhs.dot(c.cross(a)) / det,
          h = rhs.dot(a.cross(b)) / det;
  Mat4<S> r;
  r << p[1] - p[0] + f * p[1], f,  //
      p[2] - p[0] + g * p[2], g,   //
      p[3] - p[0] + h * p[3], h,   // the seed prints "g y3" here: a typo
      p[0], S(1);
  return r;
}

#define DGTEX_INSTANTIATE(S)                                                                       \
  template std::optional<Mat3<S>> square_to_quad(const std::array<Vec2<S>, 4>&);                   \
  template std::optional<Mat3<S>> quad_to_square(const std::array<Vec2<S>, 4>&);                   \
  template std::optional<Mat3<S>> quad_to_quad(const std::array<Vec2<S>, 4>&,                      \
                                               const std::array<Vec2<S>, 4>&);                     \
  template std::optional<Eigen::Matrix<S, 3, 4>> affine_2d_to_3d(const std::array<Vec2<S>, 3>&,    \
                                                                 const std::array<Vec3<S>, 3>&);   \
  template std::optional<Eigen::Matrix<S, 3, 4>> square_to_quad_3d(const std::array<Vec3<S>, 4>&); \
  template std::optional<Mat4<S>> cube_to_frustum(const std::array<Vec3<S>, 5>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
