#include "dgtex/footprint/ray_jacobian.hpp"

#include "dgtex/math/finite.hpp"

namespace dgtex {

template <class S>
ScreenTangents<S> screen_tangents(const Camera<S>& camera, const Vec3<S>& x) {
  const Mat4<S>& b = camera.world_from_screen;
  const S l = x.homogeneous().dot(camera.screen_from_world.col(3));  // l = [x 1]·A_{:,3}
  ScreenTangents<S> t;
  Mat23<S> brows;
  brows << b.template block<1, 3>(0, 0), b.template block<1, 3>(1, 0);
  t.tij = l * (brows - Eigen::Matrix<S, 2, 1>(b(0, 3), b(1, 3)) * x);
  t.tk = l * (b.template block<1, 3>(2, 0) - b(2, 3) * x);
  return t;
}

template <class S>
TextureJacobian<S> jacobian_by_slide(const Camera<S>& camera, const Vec3<S>& x, const Vec3<S>& n,
                                     const Mat23<S>& t) {
  if (!all_finite<S>(x, n, t)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  const S l = x.homogeneous().dot(camera.screen_from_world.col(3));
  if (!(std::abs(l) > S(0))) return failed<TextureJacobian<S>>(Status::at_infinity);
  if (l < S(0)) return failed<TextureJacobian<S>>(Status::behind_eye);
  const ScreenTangents<S> st = screen_tangents(camera, x);
  bool ok = false;
  const Mat23<S> xh = slide_onto_surface(st.tij, st.tk, n, &ok);  // t_i′ = t_i + α t_k
  if (!ok) return failed<TextureJacobian<S>>(Status::edge_on);
  return jacobian_from_surface_differentials(xh, t);
}

template <class S>
SlidDifferentials<S> slide_ray_onto_surface(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                            const Vec3<S>& n) {
  SlidDifferentials<S> out;
  if (!ray.valid()) {
    out.status = ray.status;
    return out;
  }
  if (!all_finite<S>(x, n)) {
    out.status = Status::non_finite_input;
    return out;
  }
  // §6: the spread at the hit, then §8's slide along d onto the tangent plane.
  const Mat23<S> spread = transfer(ray, (x - ray.origin).dot(ray.direction));
  bool ok = false;
  out.dx_dij = slide_onto_surface(spread, ray.direction, n, &ok);
  out.status = ok ? Status::ok : Status::edge_on;
  return out;
}

template <class S>
TextureJacobian<S> jacobian_at_hit(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                   const Vec3<S>& n, const Mat23<S>& tangents) {
  const SlidDifferentials<S> xh = slide_ray_onto_surface(ray, x, n);
  if (!xh.valid()) return failed<TextureJacobian<S>>(xh.status);
  return jacobian_from_surface_differentials(xh.dx_dij, tangents);  // §8: X_h Tᵀ G⁻¹
}

template <class S>
TextureJacobian<S> jacobian_at_hit_by_map(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                          const Vec3<S>& n, const Mat32<S>& duv_dx) {
  const SlidDifferentials<S> xh = slide_ray_onto_surface(ray, x, n);
  if (!xh.valid()) return failed<TextureJacobian<S>>(xh.status);
  if (!all_finite<S>(duv_dx)) return failed<TextureJacobian<S>>(Status::non_finite_input);
  TextureJacobian<S> j;
  j.duv_dij = xh.dx_dij * duv_dx;  // the chain rule: ∂(u,v)/∂(i,j) = X_h ∂(u,v)/∂x
  j.status = all_finite<S>(j.duv_dij) ? Status::ok : Status::non_finite_result;
  if (!j.valid()) j.duv_dij.setZero();
  return j;
}

template <class S>
SolidTextureJacobian<S> solid_jacobian_at_hit(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                              const Vec3<S>& n, const Mat3<S>& duvw_dx) {
  SolidTextureJacobian<S> j;
  const SlidDifferentials<S> xh = slide_ray_onto_surface(ray, x, n);
  if (!xh.valid()) {
    j.status = xh.status;
    return j;
  }
  if (!all_finite<S>(duvw_dx)) {
    j.status = Status::non_finite_input;
    return j;
  }
  j.duvw_dij = xh.dx_dij * duvw_dx;  // §1.15 by the chain rule
  j.status = all_finite<S>(j.duvw_dij) ? Status::ok : Status::non_finite_result;
  if (!j.valid()) j.duvw_dij.setZero();
  return j;
}

#define DGTEX_INSTANTIATE(S)                                                                       \
  template ScreenTangents<S> screen_tangents(const Camera<S>&, const Vec3<S>&);                    \
  template TextureJacobian<S> jacobian_by_slide(const Camera<S>&, const Vec3<S>&, const Vec3<S>&,  \
                                                const Mat23<S>&);                                  \
  template SlidDifferentials<S> slide_ray_onto_surface(const RayDifferentials<S>&, const Vec3<S>&, \
                                                       const Vec3<S>&);                            \
  template TextureJacobian<S> jacobian_at_hit(const RayDifferentials<S>&, const Vec3<S>&,          \
                                              const Vec3<S>&, const Mat23<S>&);                    \
  template TextureJacobian<S> jacobian_at_hit_by_map(const RayDifferentials<S>&, const Vec3<S>&,   \
                                                     const Vec3<S>&, const Mat32<S>&);             \
  template SolidTextureJacobian<S> solid_jacobian_at_hit(                                          \
      const RayDifferentials<S>&, const Vec3<S>&, const Vec3<S>&, const Mat3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
