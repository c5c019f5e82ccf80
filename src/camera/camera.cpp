#include "dgtex/camera/camera.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>

#include "dgtex/math/finite.hpp"

namespace dgtex {

namespace {
/// What a builder given parameters outside their range returns: all NaN, so that any camera
/// made from it is invalid (non_finite_input) rather than quietly wrong.
template <class S>
Mat4<S> not_a_matrix() {
  return Mat4<S>::Constant(std::numeric_limits<S>::quiet_NaN());
}

/// 2^−e for the exponent e of the largest |entry| of v (so v·2^−e has its largest in [½, 1));
/// 0 for a zero vector.
template <class Derived>
typename Derived::Scalar power_of_two_scale(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  const S m = v.cwiseAbs().maxCoeff();
  if (!(m > S(0))) return S(0);
  int e = 0;
  std::frexp(m, &e);
  return std::ldexp(S(1), -e);
}
}  // namespace

template <class S>
Camera<S> make_camera(const Mat4<S>& a, int width, int height) {
  Camera<S> c;
  c.width = width, c.height = height;
  c.screen_from_world = a;
  if (!all_finite<S>(a)) {
    c.status = Status::non_finite_input;
    return c;
  }
  // Invertibility on the equilibrated matrix A' = R·A·C (R, C diagonal powers of two that
  // bring every row, then every column, to a largest entry in [½, 1)): A's rows and columns mix
  // world units, depth ranges and pixel counts (a 1920-pixel screen map next to a 0.1 near
  // plane), and the LU's threshold, relative to the largest pivot, would call a well-conditioned
  // float camera singular. The scaling is exact, so A⁻¹ = C·A'⁻¹·R loses nothing.
  Mat4<S> scaled = a;
  Vec4<S> row_scale, col_scale;
  for (int k = 0; k < 4; ++k)
    row_scale(k) = power_of_two_scale(scaled.row(k)), scaled.row(k) *= row_scale(k);
  for (int k = 0; k < 4; ++k)
    col_scale(k) = power_of_two_scale(scaled.col(k)), scaled.col(k) *= col_scale(k);
  if (!(row_scale.minCoeff() > S(0)) || !(col_scale.minCoeff() > S(0))) {
    c.status = Status::singular;  // a zero row or column
    return c;
  }
  const Eigen::FullPivLU<Mat4<S>> lu(scaled);
  if (!lu.isInvertible()) {
    c.status = Status::singular;
    return c;
  }
  c.world_from_screen = col_scale.asDiagonal() * lu.inverse() * row_scale.asDiagonal();
  if (!all_finite<S>(c.world_from_screen)) c.status = Status::singular;
  return c;
}

template <class S>
Camera<S> make_camera(const Mat4<S>& model, const Mat4<S>& view, const Mat4<S>& projection,
                      const Mat4<S>& screen, int width, int height) {
  return make_camera<S>(model * view * projection * screen, width, height);  // §4: q = p·MVCS
}

template <class S>
std::optional<Mat4<S>> look_at_view(const Vec3<S>& eye, const Vec3<S>& target, const Vec3<S>& up) {
  if (!all_finite<S>(eye, target, up)) return std::nullopt;
  const Vec3<S> forward = target - eye;
  const S flen = forward.norm();
  if (!(flen > S(0))) return std::nullopt;
  const Vec3<S> z = forward / flen;
  const Vec3<S> down = -(up - up.dot(z) * z);  // camera y points down on screen
  const S dlen = down.norm();
  if (!(dlen > S(64) * std::numeric_limits<S>::epsilon() * up.norm())) return std::nullopt;
  const Vec3<S> y = down / dlen;
  const Vec3<S> x = y.cross(z);  // right-handed: x × y = z
  // Row convention: p_cam = (p − eye)·R with R's columns the camera axes in world space.
  Mat4<S> v = Mat4<S>::Identity();
  v.template block<3, 1>(0, 0) = x.transpose();
  v.template block<3, 1>(0, 1) = y.transpose();
  v.template block<3, 1>(0, 2) = z.transpose();
  v.template block<1, 3>(3, 0) = -eye * v.template block<3, 3>(0, 0);
  return v;
}

template <class S>
Mat4<S> perspective_projection(S fov_y, S aspect, S near, S far) {
  if (!(fov_y > S(0) && fov_y < std::numbers::pi_v<S>) || !(aspect > S(0)) || !(near > S(0)) ||
      !(far > near) || !std::isfinite(aspect) || !std::isfinite(far))
    return not_a_matrix<S>();
  const S c11 = S(1) / std::tan(fov_y / 2);
  Mat4<S> c = Mat4<S>::Zero();
  c(0, 0) = c11 / aspect;
  c(1, 1) = c11;
  c(2, 2) = far / (far - near);          // k = f(z − n) / ((f − n) z)
  c(2, 3) = S(1);                        // w = z
  c(3, 2) = -near * far / (far - near);  // c32, lost in the seed's printed C
  return c;
}

template <class S>
Mat4<S> orthographic_projection(S width, S height, S near, S far) {
  if (!(width > S(0)) || !(height > S(0)) || !(far > near) || !std::isfinite(width) ||
      !std::isfinite(height) || !std::isfinite(near) || !std::isfinite(far))
    return not_a_matrix<S>();
  Mat4<S> c = Mat4<S>::Zero();
  c(0, 0) = S(2) / width;
  c(1, 1) = S(2) / height;
  c(2, 2) = S(1) / (far - near);
  c(3, 2) = -near / (far - near);
  c(3, 3) = S(1);
  return c;
}

template <class S>
Mat4<S> oblique(Mat4<S> projection, S c20, S c21) {
  projection(2, 0) = c20;
  projection(2, 1) = c21;
  return projection;
}

template <class S>
Mat4<S> screen_map(int width, int height) {
  if (width <= 0 || height <= 0) return not_a_matrix<S>();
  const S hw = S(width) / 2, hh = S(height) / 2;
  Mat4<S> s = Mat4<S>::Identity();
  s(0, 0) = hw, s(1, 1) = hh;
  s(3, 0) = hw, s(3, 1) = hh;
  return s;
}

template <class S>
ScreenPoint<S> project(const Camera<S>& camera, const Vec3<S>& world) {
  ScreenPoint<S> p;
  if (!all_finite<S>(world)) {
    p.status = Status::non_finite_input;
    return p;
  }
  const Vec4<S> q = world.homogeneous() * camera.screen_from_world;
  p.w = q(3);
  if (!(std::abs(q(3)) > S(0))) {
    p.status = Status::at_infinity;
    return p;
  }
  p.ij = Vec2<S>(q(0) / q(3), q(1) / q(3));
  p.k = q(2) / q(3);
  if (!all_finite<S>(q, p.ij, p.k)) {  // a finite point so far out that x·A overflows
    ScreenPoint<S> overflowed;
    overflowed.status = Status::non_finite_result;
    return overflowed;
  }
  if (q(3) < S(0)) p.status = Status::behind_eye;
  return p;
}

template <class S>
std::optional<Camera<S>> look_at_perspective(const Vec3<S>& eye, const Vec3<S>& target,
                                             const Vec3<S>& up, S fov_y, int width, int height,
                                             S near, S far) {
  const std::optional<Mat4<S>> view = look_at_view(eye, target, up);
  if (!view || width <= 0 || height <= 0) return std::nullopt;
  return make_camera<S>(Mat4<S>::Identity(), *view,
                        perspective_projection(fov_y, S(width) / S(height), near, far),
                        screen_map<S>(width, height), width, height);
}

template <class S>
std::optional<Camera<S>> look_at_orthographic(const Vec3<S>& eye, const Vec3<S>& target,
                                              const Vec3<S>& up, S view_height, int width,
                                              int height, S near, S far) {
  const std::optional<Mat4<S>> view = look_at_view(eye, target, up);
  if (!view || width <= 0 || height <= 0) return std::nullopt;
  const S aspect = S(width) / S(height);
  return make_camera<S>(Mat4<S>::Identity(), *view,
                        orthographic_projection(view_height * aspect, view_height, near, far),
                        screen_map<S>(width, height), width, height);
}

#define DGTEX_INSTANTIATE(S)                                                                     \
  template Camera<S> make_camera(const Mat4<S>&, int, int);                                      \
  template Camera<S> make_camera(const Mat4<S>&, const Mat4<S>&, const Mat4<S>&, const Mat4<S>&, \
                                 int, int);                                                      \
  template std::optional<Mat4<S>> look_at_view(const Vec3<S>&, const Vec3<S>&, const Vec3<S>&);  \
  template Mat4<S> perspective_projection(S, S, S, S);                                           \
  template Mat4<S> orthographic_projection(S, S, S, S);                                          \
  template Mat4<S> oblique(Mat4<S>, S, S);                                                       \
  template Mat4<S> screen_map(int, int);                                                         \
  template ScreenPoint<S> project(const Camera<S>&, const Vec3<S>&);                             \
  template std::optional<Camera<S>> look_at_perspective(const Vec3<S>&, const Vec3<S>&,          \
                                                        const Vec3<S>&, S, int, int, S, S);      \
  template std::optional<Camera<S>> look_at_orthographic(const Vec3<S>&, const Vec3<S>&,         \
                                                         const Vec3<S>&, S, int, int, S, S);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
