// J = ∂(u,v)/∂(i,j) at a ray's hit (seed §8): the stage of the data path that turns a camera
// ray's differentials — straight from the camera, or carried through mirrors and glass by the
// wavefront module — into the texture Jacobian of the surface it hits. The renderer, the
// specular footprint (§12.1), the reference pixel footprint and the examples all call it, so
// the slide and the solve exist once:
//   X   = transfer(ray, t) with t = (x − o)·d   the ray's spread at the hit x (§6)
//   X_h = X − (X nᵀ)/(d·n) d                    slid along d onto the plane ⊥ n (§8, Igehy)
//   J   = X_h Tᵀ G⁻¹                            parametric (u,v) with tangents T, G = T Tᵀ
//   J   = X_h ∂(u,v)/∂x                         a functional map's gradient (§11)
//   J₃  = X_h ∂(u,v,w)/∂x                       a solid texture (§1.15)
#pragma once

#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/texture_jacobian.hpp"

namespace dgtex {

/// §8: the screen tangents at a world point at constant depth k, t_i and t_j (rows of the
/// 2×3), and t_k, from B = A⁻¹: [t_i; t_j] = l (B_{01,012} − [b03; b13]·x), t_k = l (b_2 −
/// b23 x), with l = [x 1]·A_{:,3}.
template <class S>
struct ScreenTangents {
  Mat23<S> tij = Mat23<S>::Zero();
  Vec3<S> tk = Vec3<S>::Zero();
};
template <class S>
ScreenTangents<S> screen_tangents(const Camera<S>& camera, const Vec3<S>& x);

/// §8 from the camera: slides the screen tangents t_i, t_j along t_k onto the surface
/// (normal n) at x, then J = [t_i′; t_j′] Tᵀ G⁻¹. Equals §7.1.
template <class S>
TextureJacobian<S> jacobian_by_slide(const Camera<S>& camera, const Vec3<S>& x,
                                     const Vec3<S>& normal, const Mat23<S>& tangents);

/// The ray's position differentials slid onto the tangent plane ⊥ `normal` at the hit `x`
/// (which must lie on the ray): X_h. Status: the ray's own when it is invalid, edge_on when it
/// grazes the plane, non_finite_input for a non-finite x or normal; X_h is zero then.
template <class S>
struct SlidDifferentials {
  Mat23<S> dx_dij = Mat23<S>::Zero();  ///< X_h = ∂x/∂(i,j) on the surface
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }
};
template <class S>
SlidDifferentials<S> slide_ray_onto_surface(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                            const Vec3<S>& normal);

/// The stage: J at the hit x of `ray` on a surface with unit normal `normal` and tangents
/// T = [x_u; x_v] (§8). The status says why not: the ray's, edge_on, degenerate_tangents.
template <class S>
TextureJacobian<S> jacobian_at_hit(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                   const Vec3<S>& normal, const Mat23<S>& tangents);

/// The same for (u,v) from a functional map with gradient ∂(u,v)/∂x (3×2, world space).
template <class S>
TextureJacobian<S> jacobian_at_hit_by_map(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                          const Vec3<S>& normal, const Mat32<S>& duv_dx);

/// ∂(u,v,w)/∂(i,j) at the hit for a solid texture whose coordinates have gradient
/// ∂(u,v,w)/∂x (3×3, world space) (§1.15, §8).
template <class S>
SolidTextureJacobian<S> solid_jacobian_at_hit(const RayDifferentials<S>& ray, const Vec3<S>& x,
                                              const Vec3<S>& normal, const Mat3<S>& duvw_dx);

}  // namespace dgtex
