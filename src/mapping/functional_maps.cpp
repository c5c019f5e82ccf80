#include "dgtex/mapping/functional_maps.hpp"

#include <Eigen/LU>  // 3×3 inverse
#include <cmath>
#include <limits>
#include <numbers>

#include "dgtex/math/finite.hpp"

namespace dgtex {

namespace {

/// u = ½ + atan2(y, x)/(2π) and its gradient (0 along z). Requires ρ² > 0.
template <class S>
void longitude(const Vec3<S>& x, S rho2, MapSample<S>& m) {
  const S two_pi = S(2) * std::numbers::pi_v<S>;
  m.uv(0) = S(0.5) + std::atan2(x(1), x(0)) / two_pi;
  m.duv_dxyz(0, 0) = -x(1) / (two_pi * rho2);
  m.duv_dxyz(1, 0) = x(0) / (two_pi * rho2);
}

template <class S>
bool on_axis(const Vec3<S>& x, S rho2) {
  return !(rho2 > std::numeric_limits<S>::epsilon() * std::numeric_limits<S>::epsilon() *
                      x.squaredNorm()) ||
         rho2 == S(0);
}

}  // namespace

template <class S>
MapSample<S> planar_map(const Vec3<S>& x) {
  if (!x.allFinite()) return failed<MapSample<S>>(Status::non_finite_input);
  MapSample<S> m;
  m.uv = Vec2<S>(x(0) / 2 + S(0.5), x(1) / 2 + S(0.5));  // §11.5
  m.duv_dxyz(0, 0) = S(0.5);
  m.duv_dxyz(1, 1) = S(0.5);
  return m;
}

template <class S>
MapSample<S> cylindrical_map(const Vec3<S>& x) {
  if (!x.allFinite()) return failed<MapSample<S>>(Status::non_finite_input);
  const S rho2 = x(0) * x(0) + x(1) * x(1);
  if (on_axis(x, rho2)) return failed<MapSample<S>>(Status::pole);
  MapSample<S> m;  // §11.2
  longitude(x, rho2, m);
  m.uv(1) = x(2) / 2 + S(0.5);
  m.duv_dxyz(2, 1) = S(0.5);
  return m;
}

template <class S>
MapSample<S> spherical_map(const Vec3<S>& x) {
  if (!x.allFinite()) return failed<MapSample<S>>(Status::non_finite_input);
  const S rho2 = x(0) * x(0) + x(1) * x(1);
  if (on_axis(x, rho2)) return failed<MapSample<S>>(Status::pole);
  MapSample<S> m;  // §11.3, with the corrected +atan2 for the latitude
  longitude(x, rho2, m);
  const S rho = std::sqrt(rho2), r2 = rho2 + x(2) * x(2), pi = std::numbers::pi_v<S>;
  m.uv(1) = S(0.5) + std::atan2(x(2), rho) / pi;
  m.duv_dxyz(0, 1) = -x(0) * x(2) / (rho * r2 * pi);
  m.duv_dxyz(1, 1) = -x(1) * x(2) / (rho * r2 * pi);
  m.duv_dxyz(2, 1) = rho / (r2 * pi);
  return m;
}

template <class S>
MapSample<S> cube_map(const Vec3<S>& x) {
  if (!x.allFinite()) return failed<MapSample<S>>(Status::non_finite_input);
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(x(k)) > std::abs(x(axis))) axis = k;
  const S ma = std::abs(x(axis));
  if (!(ma > S(0))) return failed<MapSample<S>>(Status::pole);
  const bool positive = x(axis) > S(0);
  // OpenGL's table: (sc, tc) = (s_sign·x[s_axis], t_sign·x[t_axis]) per face.
  struct Face {
    int s_axis;
    S s_sign;
    int t_axis;
    S t_sign;
  };
  static constexpr Face table[6] = {
      {2, -1, 1, -1},  // +x: sc = −z, tc = −y
      {2, +1, 1, -1},  // −x: sc = +z, tc = −y
      {0, +1, 2, +1},  // +y: sc = +x, tc = +z
      {0, +1, 2, -1},  // −y: sc = +x, tc = −z
      {0, +1, 1, -1},  // +z: sc = +x, tc = −y
      {0, -1, 1, -1},  // −z: sc = −x, tc = −y
  };
  const int face = 2 * axis + (positive ? 0 : 1);
  const Face& f = table[face];
  const S sc = f.s_sign * x(f.s_axis), tc = f.t_sign * x(f.t_axis);
  const S dma = positive ? S(1) : S(-1);  // ∂|x_axis|/∂x_axis
  MapSample<S> m;
  m.face = static_cast<CubeFace>(face);
  m.uv = Vec2<S>(S(0.5) + sc / (2 * ma), S(0.5) + tc / (2 * ma));  // §11.4
  m.duv_dxyz(f.s_axis, 0) = f.s_sign / (2 * ma);
  m.duv_dxyz(f.t_axis, 1) = f.t_sign / (2 * ma);
  // (sc/ma)/ma, not sc/ma²: the square of a tiny |x| underflows while the derivative, ≤ 1/(2|x|),
  // is representable.
  m.duv_dxyz(axis, 0) = -(sc / ma) * dma / (2 * ma);
  m.duv_dxyz(axis, 1) = -(tc / ma) * dma / (2 * ma);
  if (!all_finite<S>(m.uv, m.duv_dxyz)) return failed<MapSample<S>>(Status::non_finite_result);
  return m;
}

template <class S>
MapTangents<S> tangents_from_map(const Mat32<S>& duv_dxyz, const Vec3<S>& normal) {
  MapTangents<S> t;
  if (!(duv_dxyz.allFinite() && normal.allFinite())) {
    t.status = Status::non_finite_input;
    return t;
  }
  Mat3<S> f;  // §11.1: F = ∂(u,v,n)/∂(x,y,z), columns ∇u, ∇v, N
  f << duv_dxyz, normal.transpose();
  const S det = f.determinant();
  const S scale = f.col(0).norm() * f.col(1).norm() * f.col(2).norm();
  if (!(std::abs(det) > S(64) * std::numeric_limits<S>::epsilon() * scale)) {
    t.status = Status::singular;
    return t;
  }
  const Mat3<S> inv = f.inverse();
  t.tangents = inv.topRows(2);
  if (!t.tangents.allFinite()) {
    t.tangents.setZero();
    t.status = Status::non_finite_result;
  }
  return t;
}

#define DGTEX_INSTANTIATE(S)                             \
  template MapSample<S> planar_map(const Vec3<S>&);      \
  template MapSample<S> cylindrical_map(const Vec3<S>&); \
  template MapSample<S> spherical_map(const Vec3<S>&);   \
  template MapSample<S> cube_map(const Vec3<S>&);        \
  template MapTangents<S> tangents_from_map(const Mat32<S>&, const Vec3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
