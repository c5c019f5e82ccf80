// Functional parametrizations (u,v) = f(x,y,z) (seed §11): planar, cylindrical, spherical and
// cube maps, their Jacobians ∂(u,v)/∂(x,y,z), and the surface tangents x_u, x_v they induce
// on a surface with normal N (§11.1).
//
// dgtex's maps return (u,v) in [0,1]², ready for texture lookup (the seed's raw forms are
// affine rescalings of these; the Jacobian columns scale with them):
//   planar       u = x/2 + ½,                 v = y/2 + ½                         (§11.5)
//   cylindrical  u = ½ + atan2(y, x)/(2π),    v = z/2 + ½        (seed: v = atan2, u = 1 − z)
//   spherical    u = ½ + atan2(y, x)/(2π),    v = ½ + atan2(z, √(x²+y²))/π   (§11.3 with the
//                corrected +atan2: v grows towards +z)
//   cube         six faces by the major axis, OpenGL's cube-map table (§11.4: six, not eight)
// The seam: atan2 jumps at the −x half-plane (u = 0 ↔ 1). The Jacobian there is the analytic,
// one-sided derivative — continuous across the seam, with no 2π jump. On the z axis
// (cylindrical, spherical) or at the origin (spherical, cube) the angle is undefined: the
// sample is invalid (Status::pole) with a zero Jacobian, never NaN.
#pragma once

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/status.hpp"

namespace dgtex {

/// Cube faces in OpenGL order.
enum class CubeFace { pos_x = 0, neg_x, pos_y, neg_y, pos_z, neg_z, none = -1 };

template <class S>
struct MapSample {
  Vec2<S> uv = Vec2<S>::Zero();
  Mat32<S> duv_dxyz = Mat32<S>::Zero();  ///< ∂(u,v)/∂(x,y,z), 3×2: row a = ∂(u,v)/∂x_a
  CubeFace face = CubeFace::none;        ///< the cube face (cube map only)
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

template <class S>
MapSample<S> planar_map(const Vec3<S>& x);
template <class S>
MapSample<S> cylindrical_map(const Vec3<S>& x);
template <class S>
MapSample<S> spherical_map(const Vec3<S>& x);
/// Face by argmax |x_k| (ties go to the lower axis index: x before y before z).
template <class S>
MapSample<S> cube_map(const Vec3<S>& x);

template <class S>
struct MapTangents {
  Mat23<S> tangents = Mat23<S>::Zero();  ///< rows x_u, x_v, lying in the surface's tangent plane
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

/// §11.1: with F = [∇uᵀ | ∇vᵀ | Nᵀ] = ∂(u,v,n)/∂(x,y,z), the rows of F⁻¹ are x_u, x_v, x_n.
/// N may be any nonzero multiple of the surface normal. Singular (Status::singular) where ∇u,
/// ∇v and N are dependent — e.g. a planar map on a surface whose normal ⊥ z.
template <class S>
MapTangents<S> tangents_from_map(const Mat32<S>& duv_dxyz, const Vec3<S>& normal);

}  // namespace dgtex
