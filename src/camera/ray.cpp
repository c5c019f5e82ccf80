#include "dgtex/camera/ray.hpp"

#include <cmath>
#include <limits>

#include "dgtex/math/finite.hpp"

namespace dgtex {

namespace {

template <class S>
constexpr S kNoise = S(16) * std::numeric_limits<S>::epsilon();

template <class S>
Vec3<S> spatial_row(const Camera<S>& camera, int r) {
  return camera.world_from_screen.template block<1, 3>(r, 0);
}

/// Whether c_w is rounding noise: small against the rows it is made of, at the scale of B's
/// rounding (B is a computed inverse, so its exact zeros come out as ~ε·|row|).
template <class S>
bool cw_is_zero(const Camera<S>& camera, Vec2<S> ij, S cw) {
  const Mat4<S>& b = camera.world_from_screen;
  const S scale =
      std::abs(ij(0)) * b.row(0).norm() + std::abs(ij(1)) * b.row(1).norm() + b.row(3).norm();
  return !(std::abs(cw) > kNoise<S> * scale);
}

/// Whether b23 is negligible: the eye e = b_2/b23 is so far that |b23|·|p0| ≤ noise·|b_2|.
template <class S>
bool b23_is_zero(const Camera<S>& camera, const Vec4<S>& c, bool cw_zero) {
  const S b23 = camera.world_from_screen(2, 3);
  if (b23 == S(0)) return true;
  if (cw_zero) return false;
  const S p0 = (c.template head<3>() / c(3)).norm();
  return std::abs(b23) * p0 <= kNoise<S> * spatial_row(camera, 2).norm();
}

}  // namespace

template <class S>
Vec4<S> screen_row(const Camera<S>& camera, Vec2<S> ij) {
  const Mat4<S>& b = camera.world_from_screen;
  return ij(0) * b.row(0) + ij(1) * b.row(1) + b.row(3);  // [i j 1]·B_{rows 0,1,3}
}

template <class S>
Ray<S> ray_from_screen(const Camera<S>& camera, Vec2<S> ij) {
  Ray<S> ray;
  if (!camera.valid()) {
    ray.status = camera.status;
    return ray;
  }
  if (!all_finite<S>(ij)) {
    ray.status = Status::non_finite_input;
    return ray;
  }
  const Vec4<S> c = screen_row(camera, ij);
  const bool cw_zero = cw_is_zero(camera, ij, c(3));
  const bool b23_zero = b23_is_zero(camera, c, cw_zero);
  const S b23 = camera.world_from_screen(2, 3);
  const Vec3<S> b2 = spatial_row(camera, 2);
  Vec3<S> direction;
  if (!b23_zero) {  // cases 1 and 3: from the eye, t = 1/(b23 k + c_w) = w_s > 0 in front
    ray.origin = b2 / b23;
    direction = c.template head<3>() - (cw_zero ? S(0) : c(3)) * ray.origin;
    ray.ray_case = cw_zero ? RayCase::reverse_infinite : RayCase::perspective;
  } else if (!cw_zero) {  // case 2: from the near plane, t = k/c_w
    ray.origin = c.template head<3>() / c(3);
    direction = c(3) > S(0) ? b2 : Vec3<S>(-b2);
    ray.ray_case = RayCase::parallel;
  } else {  // case 4: [i j k 1]B has w ≡ 0 for every k
    ray.status = Status::at_infinity;
    return ray;
  }
  const S len = direction.norm();
  if (!(len > S(0)) || !all_finite<S>(ray.origin, direction)) {
    ray = Ray<S>{};
    ray.status = Status::non_finite_result;
    return ray;
  }
  ray.direction = direction / len;
  return ray;
}

template <class S>
std::optional<Vec3<S>> unproject(const Camera<S>& camera, Vec2<S> ij, S k) {
  const Vec4<S> h = Vec4<S>(ij(0), ij(1), k, S(1)) * camera.world_from_screen;
  if (!(std::abs(h(3)) > S(0)) || !all_finite<S>(h)) return std::nullopt;
  return Vec3<S>(h.template head<3>() / h(3));
}

template <class S>
S ray_parameter_52(const Camera<S>& camera, Vec2<S> ij, S k) {
  return S(1) / (camera.world_from_screen(2, 3) * k + screen_row(camera, ij)(3));
}
template <class S>
S depth_from_ray_parameter_52(const Camera<S>& camera, Vec2<S> ij, S t) {
  return (S(1) - screen_row(camera, ij)(3) * t) / (camera.world_from_screen(2, 3) * t);
}
template <class S>
S ray_parameter_53(const Camera<S>& camera, Vec2<S> ij, S k) {
  return k / (camera.world_from_screen(2, 3) * k + screen_row(camera, ij)(3));
}
template <class S>
S depth_from_ray_parameter_53(const Camera<S>& camera, Vec2<S> ij, S t) {
  return screen_row(camera, ij)(3) * t / (S(1) - camera.world_from_screen(2, 3) * t);
}

template <class S>
Ray<S> ray_through_world_point(const Camera<S>& camera, const Vec3<S>& x0) {
  Ray<S> ray;
  if (!all_finite<S>(x0)) {
    ray.status = Status::non_finite_input;
    return ray;
  }
  // w = [i j k 1]·B_{:,3} = 1/w_s, so ∂x/∂k = (b_2 − b23 x0)/w = (b_2 − b23 x0)·w_s.
  const S ws = x0.homogeneous().dot(camera.screen_from_world.col(3));
  const S b23 = camera.world_from_screen(2, 3);
  const Vec3<S> direction = (spatial_row(camera, 2) - b23 * x0) * ws;
  ray.origin = x0;
  ray.ray_case = b23 == S(0) ? RayCase::parallel : RayCase::perspective;
  const S len = direction.norm();
  if (!std::isfinite(ws) || !std::isfinite(len)) {  // a finite x0 so far out that it overflows
    Ray<S> overflowed;
    overflowed.status = Status::non_finite_result;
    return overflowed;
  }
  if (!(ws > S(0)) || !(len > S(0))) {
    ray.status = ws == S(0) ? Status::at_infinity : Status::behind_eye;
    if (len > S(0) && std::isfinite(len)) ray.direction = direction / len;
    return ray;
  }
  ray.direction = direction / len;
  return ray;
}

#define DGTEX_INSTANTIATE(S)                                               \
  template Vec4<S> screen_row(const Camera<S>&, Vec2<S>);                  \
  template Ray<S> ray_from_screen(const Camera<S>&, Vec2<S>);              \
  template std::optional<Vec3<S>> unproject(const Camera<S>&, Vec2<S>, S); \
  template S ray_parameter_52(const Camera<S>&, Vec2<S>, S);               \
  template S depth_from_ray_parameter_52(const Camera<S>&, Vec2<S>, S);    \
  template S ray_parameter_53(const Camera<S>&, Vec2<S>, S);               \
  template S depth_from_ray_parameter_53(const Camera<S>&, Vec2<S>, S);    \
  template Ray<S> ray_through_world_point(const Camera<S>&, const Vec3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
