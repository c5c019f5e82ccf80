// Texture-to-screen Jacobians (seed §7, §8): J = ∂(u,v)/∂(i,j), 2×2 in the row convention,
// [du dv] = [di dj]·J — "the change in (u, v) per pixel step in i and in j". Rows: ∂(u,v)/∂i,
// ∂(u,v)/∂j. Four routes, which agree wherever more than one applies (tested):
//   §7.1   method of tangents: J = p3 (T M_x)⁻¹, from A, the point and its tangents;
//   §7.1.1 the same with a separated screen map A = A′D (diagonal D);
//   §7.2   from a projective map [ũ ṽ w̃] = [i j 1]·M (and the seed's "mild perspective"
//          approximation, only as a named, documented-inaccurate option);
//   §7.3   from texture–screen correspondences by the 1/w trick (Heckbert & Moreton);
//   §8     by sliding the ray differentials onto the tangent plane: the route that still works
//          after reflections and refractions (wavefront tracing). The stages that start from a
//          camera or a ray, jacobian_at_hit() among them, are in ray_jacobian.hpp; this header
//          is the value type and the camera-free routes, light enough for the texture module.
// A Jacobian that cannot be had says why (Status); "no derivatives" is never a zero matrix.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/status.hpp"

namespace dgtex {

/// J = ∂(u,v)/∂(i,j): texture units per pixel.
template <class S>
struct TextureJacobian {
  Mat2<S> duv_dij = Mat2<S>::Zero();
  Status status = Status::no_derivatives;  ///< a default Jacobian has no derivatives
  bool valid() const { return status == Status::ok; }
  /// The same Jacobian in another precision (e.g. a double-precision renderer's J for the
  /// float texture lookups), status kept.
  template <class T>
  TextureJacobian<T> cast() const {
    return {duv_dij.template cast<T>(), status};
  }
};

/// ∂(u,v,w)/∂(i,j) (2×3) for solid (3-D) textures (§1.15, §8).
template <class S>
struct SolidTextureJacobian {
  Mat23<S> duvw_dij = Mat23<S>::Zero();
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }
};

/// §7.1: J = p3 (T M_x)⁻¹ with p_c = [x 1]·A_{:,c}, (i, j) = (p0, p1)/p3 and
/// M_x = A_{0..2,0..1} − A_{0..2,3}·[i j] (3×2). `screen_from_world` is A; x the surface point;
/// `tangents` T = [x_u; x_v]. behind_eye for p3 ≤ 0 (the formula holds but the point is
/// invisible), edge_on where T M_x is singular (a silhouette).
template <class S>
TextureJacobian<S> jacobian_by_tangents(const Mat4<S>& screen_from_world, const Vec3<S>& x,
                                        const Mat23<S>& tangents);

/// §7.1.1: the same for A = A′·D with D = [[d00,0,0,0],[0,d11,0,0],[0,0,d22,0],[d30,d31,0,1]]:
/// J = p3·diag(1/d00, 1/d11)·(T M_kl)⁻¹ — the inverse covers (T M_kl) only.
template <class S>
TextureJacobian<S> jacobian_by_tangents_separated(const Mat4<S>& ndc_from_world,
                                                  const Mat4<S>& screen, const Vec3<S>& x,
                                                  const Mat23<S>& tangents);

/// §7.2: J of (u, v) = (ũ, ṽ)/w̃ with [ũ ṽ w̃] = [i j 1]·M (3×3), at screen point (i, j).
template <class S>
TextureJacobian<S> jacobian_from_projective_map(const Mat3<S>& uv_from_ij, Vec2<S> ij);

/// The seed's "mild perspective" approximation (1/w̃)[[ũ_i ṽ_i],[ũ_j ṽ_j]]. INACCURATE (median
/// 6%, up to 32% off for modest perspective, formulas.md §7.2); kept only as a named option.
template <class S>
TextureJacobian<S> jacobian_mild_perspective_approximation(const Mat3<S>& uv_from_ij, Vec2<S> ij);

/// One texture–screen correspondence: screen (i, j), texture (u, v), and the clip-space w of
/// the vertex, w = [x 1]·A_{:,3} (§7.3).
template <class S>
struct Correspondence {
  Vec2<S> ij;
  Vec2<S> uv;
  S w;
};

/// §7.3: M with [i_k j_k 1]·M = [u_k/w_k  v_k/w_k  1/w_k] for three correspondences, so that
/// [ũ ṽ w̃] = [i j 1]·M is exact for a planar triangle with affine (u, v). nullopt when the
/// screen points are collinear or a w is 0 / not finite.
template <class S>
std::optional<Mat3<S>> projective_map_from_correspondences(
    const std::array<Correspondence<S>, 3>& points);

/// §7.3 for more than three points: the Jacobian at each point from the map through it and
/// its two nearest neighbours in screen space — the second taken as the nearest that is not
/// (nearly) collinear with the first, since on regular grids the two nearest are often
/// opposite each other. Ties by index; Status::singular where no triangle can be formed.
template <class S>
std::vector<TextureJacobian<S>> jacobians_from_correspondences(
    const std::vector<Correspondence<S>>& points);

/// §8 / Igehy: slide position differentials X (2×3) along the ray direction d onto the plane
/// ⊥ n: X_h = X − (X nᵀ)/(d·n) d. `ok` false (edge_on) when d·n ≈ 0 (grazing).
template <class S>
Mat23<S> slide_onto_surface(const Mat23<S>& dx_dij, const Vec3<S>& ray_direction,
                            const Vec3<S>& normal, bool* ok = nullptr);

/// §8 completed: J = X_h Tᵀ G⁻¹ for slid differentials X_h (in the tangent plane) and the
/// surface tangents T (G = T Tᵀ).
template <class S>
TextureJacobian<S> jacobian_from_surface_differentials(const Mat23<S>& dx_dij_on_surface,
                                                       const Mat23<S>& tangents);

/// §8, solid textures: ∂(u,v,w)/∂(i,j) = X_h · (∂(x,y,z)/∂(u,v,w))⁻¹.
template <class S>
SolidTextureJacobian<S> solid_jacobian_from_surface_differentials(const Mat23<S>& dx_dij_on_surface,
                                                                  const Mat3<S>& dxyz_duvw);

}  // namespace dgtex
