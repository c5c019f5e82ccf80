// The renderer's hit record: the library's Neighborhood at the hit (seed §1) plus what shading
// needs beyond it. Exact shapes give their own neighbourhood (from the parametric surfaces'
// derivatives); a mesh triangle gives the flat triangle's, with the curvature of the
// interpolated vertex normals (mesh/triangle_hit.hpp).
#pragma once

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/wavefront/interface.hpp"

namespace dgtex::render {

struct SurfaceHit {
  double t = 0;       ///< ray parameter (the ray's direction is unit: a distance)
  int object = -1;    ///< index into Scene::objects
  int material = -1;  ///< index into World::materials()
  /// The surface at the hit, world space. Invalid (position and uv only) at a sphere's pole,
  /// a cone's apex, a triangle with degenerate tangents.
  Neighborhood<double> surface;
  /// The texture coordinates at the hit: surface.uv for exact shapes, the interpolated UVs on
  /// meshes (zero for a mesh without UVs).
  Vec2<double> uv = Vec2<double>::Zero();
  /// Whether the surface's parameters are those (u, v), so that its tangents are ∂x/∂(u,v);
  /// false on a triangle without usable UVs, whose neighbourhood is over its barycentric
  /// coordinates (it still shades and reflects; its texture lookups have no derivatives).
  bool surface_uv = true;
  Vec3<double> object_position = Vec3<double>::Zero();   ///< for the §11 maps and solid textures
  Vec3<double> geometric_normal = Vec3<double>::Zero();  ///< unit; outward on closed shapes
  /// Unit, on the geometric normal's side: surface.normal for exact shapes (the closed form
  /// where the surface is invalid), the interpolated vertex normal on meshes.
  Vec3<double> shading_normal = Vec3<double>::Zero();
  /// A tangent frame for normal maps: exact shapes, the surface's (x_u, x_v); meshes, the
  /// interpolated MikkTSpace (or file) tangent and bitangent.
  Mat23<double> shading_tangents = Mat23<double>::Zero();
  /// The frame's handedness on meshes (MikkTSpace's w, ±1; 0 elsewhere: taken from x_u × x_v).
  double tangent_sign = 0;

  /// The §12 interface (shading normal, W of the surface) facing a ray along `direction`;
  /// invalid where the surface is.
  Interface<double> interface(const Vec3<double>& direction) const {
    if (!surface.valid()) {
      Interface<double> s;
      s.status = surface.status;
      return s;
    }
    return facing_interface(surface.position, shading_normal, normal_gradient(surface), direction);
  }
};

}  // namespace dgtex::render
