// Private to the renderer: a diffuse hit's texture coordinates and footprint — the data path's
// hit → J stage (footprint/ray_jacobian.hpp) for the surface's own (u,v) and for the §11 maps,
// then the material's (u,v) scale and offset and the wrap's period; and the lookup over that
// footprint that every shading step (albedo, bump and normal maps) makes.
#pragma once

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/footprint.hpp"
#include "dgtex/render/hit.hpp"
#include "dgtex/render/scene.hpp"
#include "dgtex/texture/texture.hpp"

namespace dgtex::render::detail {

/// Texture coordinates at a diffuse hit: (u,v) as the texture sees them, J = ∂(u,v)/∂(i,j) and
/// the tangents ∂x/∂(u,v) in those coordinates.
struct TexCoords {
  Vec2<double> uv = Vec2<double>::Zero();
  TextureJacobian<double> j;
  Mat23<double> tangents = Mat23<double>::Zero();
  bool has_tangents = false;
  Vec3<double> normal = Vec3<double>::Zero();  ///< the plane J was slid onto
};

/// `at`: the ray's differentials advanced to the hit. `object_from_world`: the object's L⁻¹.
/// `wrap`: the texture's, to reduce (u,v) to one period in double precision (nullptr: none).
TexCoords texture_coords(const SurfaceHit& hit, const RayDifferentials<double>& at,
                         const MaterialDesc& m, const Mat3<double>& object_from_world,
                         const Wrap* wrap);

/// The lookup at (u,v) over the footprint J defines, in the texture's float precision.
TextureSample lookup(const Texture& t, const Vec2<double>& uv, const TextureJacobian<double>& j,
                     const FilterOptions& options);
/// A lookup's first three channels (one channel: grey).
Color rgb(const TextureSample& s, int channels);

}  // namespace dgtex::render::detail
