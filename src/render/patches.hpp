// Private to the renderer: bilinear and bicubic Bézier patches, intersected exactly by Newton's
// method from a hit on their tessellation (which Embree finds).
#pragma once

#include "dgtex/geometry/surface_derivatives.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/render/scene.hpp"

namespace dgtex::render::detail {

/// The patch's derivatives at (u, v) (object space), for either patch kind.
SurfaceDerivatives<double> patch_derivatives(const ObjectDesc& obj, double u, double v);

/// The tessellation that seeds the exact intersection (object space).
Mesh patch_tessellation(const ObjectDesc& obj);

/// Newton's method on p(u, v) = o + t d (object space) from a hit on the patch's tessellation:
/// the exact intersection near it, to rounding. False if it does not converge inside [0, 1]²
/// (grazing rays near a silhouette); then the tessellated hit stands.
bool refine_patch_hit(const ObjectDesc& obj, const Vec3<double>& o, const Vec3<double>& d,
                      Vec2<double>& uv, double& t);

}  // namespace dgtex::render::detail
