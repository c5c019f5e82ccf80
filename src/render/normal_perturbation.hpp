// Private to the renderer: bump maps (the filtered height's derivative, Blinn 1978) and
// tangent-space normal maps, through the hit's tangent frame.
#pragma once

#include "dgtex/render/world.hpp"
#include "texture_coords.hpp"

namespace dgtex::render::detail {

/// The shading normal `n` after the material's bump or normal map (unchanged without one, or
/// without tangents). `spread`, if given, receives the normal map's spread under the footprint
/// as a world-space covariance of the normal's tangential components (3×3, in the map's
/// tangent plane; shading/specular_aa.hpp's moments), zero without a normal map.
Vec3<double> perturbed_normal(const World& world, const SurfaceHit& hit, const TexCoords& tc,
                              const MaterialDesc& m, const FilterOptions& options,
                              const Vec3<double>& n, Mat3<double>* spread = nullptr);

}  // namespace dgtex::render::detail
