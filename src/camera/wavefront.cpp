#include "dgtex/camera/wavefront.hpp"

#include <cmath>
#include <limits>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/small_matrix.hpp"

namespace dgtex {

template <class S>
RayDifferentials<S> camera_ray_differentials(const Camera<S>& camera, Vec2<S> ij) {
  RayDifferentials<S> r;
  const Ray<S> ray = ray_from_screen(camera, ij);
  if (!ray.valid()) {
    r.status = ray.status;
    return r;
  }
  const Mat4<S>& b = camera.world_from_screen;
  const Vec4<S> c = screen_row(camera, ij);
  Mat23<S> brows;  // spatial parts b_0, b_1
  brows << b.template block<1, 3>(0, 0), b.template block<1, 3>(1, 0);
  const Eigen::Matrix<S, 2, 1> b3(b(0, 3), b(1, 3));  // b03, b13

  // The unnormalised direction and its derivative (§6): d_raw = c_xyz − c_w e (cases 1, 3),
  // so ∂d_raw/∂(i,j) = B_{01,012} − [b03; b13]·e; or ±b_2, constant (case 2).
  Vec3<S> draw;
  Mat23<S> ddraw = Mat23<S>::Zero();
  if (ray.ray_case == RayCase::parallel) {
    draw = ray.direction;
  } else {
    draw = c.template head<3>() - (ray.ray_case == RayCase::perspective ? c(3) : S(0)) * ray.origin;
    ddraw = brows - b3 * ray.origin;
  }
  const S len = draw.norm();
  r.direction = draw / len;
  // ∂d = ∂d_raw (I − dᵀd)/|d_raw| (the quotient rule of §6, restored).
  r.ddirection_dij = ddraw * (Mat3<S>::Identity() - r.direction.transpose() * r.direction) / len;

  if (ray.ray_case == RayCase::reverse_infinite) {  // no near plane: the rays start at the eye
    r.origin = ray.origin;
    r.dorigin_dij.setZero();
  } else {  // p0 = c_xyz/c_w, ∂p0/∂(i,j) = (B_{01,012} − [b03; b13]·p0)/c_w (§6's J)
    r.origin = c.template head<3>() / c(3);
    r.dorigin_dij = (brows - b3 * r.origin) / c(3);
  }
  if (!all_finite<S>(r.origin, r.direction, r.dorigin_dij, r.ddirection_dij)) {
    r = RayDifferentials<S>{};
    r.status = Status::non_finite_result;
  }
  return r;
}

template <class S>
WavefrontCurvature<S> wavefront_curvature(const RayDifferentials<S>& r, S t) {
  WavefrontCurvature<S> w;
  if (!r.valid()) {
    w.status = r.status;
    return w;
  }
  const Mat23<S> x = transfer(r, t);
  const Vec3<S> xi = x.row(0) - x.row(0).dot(r.direction) * r.direction;
  const Vec3<S> xj = x.row(1) - x.row(1).dot(r.direction) * r.direction;
  const Vec3<S> axis = xi.norm() >= xj.norm() ? xi : xj;
  // At a focus X(t) cancels to rounding noise of X + t·Dd: no tensor can be read from it.
  const S noise = S(64) * std::numeric_limits<S>::epsilon() *
                  (r.dorigin_dij.norm() + std::abs(t) * r.ddirection_dij.norm());
  if (!(axis.norm() > noise)) {
    w.status = Status::singular;  // every ray through one point: the eye or a focus
    return w;
  }
  w.e1 = axis.normalized();
  w.e2 = r.direction.cross(w.e1);
  Mat23<S> e;
  e << w.e1, w.e2;
  const Mat2<S> x2 = x * e.transpose(), d2 = r.ddirection_dij * e.transpose();
  const auto inv = inverse(x2);
  if (!inv) {
    w.status = Status::singular;
    return w;
  }
  w.q = -(*inv) * d2;  // dn = −dx Q, so D₂ = −X₂ Q
  return w;
}

template <class S>
std::optional<S> camera_wavefront_curvature(const Camera<S>& camera, Vec2<S> ij) {
  const Vec4<S> c = screen_row(camera, ij);
  if (!(std::abs(c(3)) > S(0))) return std::nullopt;
  const Mat4<S>& b = camera.world_from_screen;
  const S b23 = b(2, 3);
  const Vec3<S> p0 = c.template head<3>() / c(3);
  const Vec3<S> g = b.template block<1, 3>(2, 0) - b23 * p0;  // §6: g = b_2 − b23 p0
  const S kappa = b23 / g.norm();
  if (!std::isfinite(kappa)) return std::nullopt;  // a non-finite or overflowing (i, j)
  return kappa;
}

#define DGTEX_INSTANTIATE(S)                                                         \
  template RayDifferentials<S> camera_ray_differentials(const Camera<S>&, Vec2<S>);  \
  template WavefrontCurvature<S> wavefront_curvature(const RayDifferentials<S>&, S); \
  template std::optional<S> camera_wavefront_curvature(const Camera<S>&, Vec2<S>);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
