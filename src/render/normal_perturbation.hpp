// Private to the renderer: bump maps (the filtered height's derivative, Blinn 1978) and
// tangent-space normal maps, through the hit's tangent frame.
#pragma once

#include "dgtex/render/world.hpp"
#include "texture_coords.hpp"

namespace dgtex::render::detail {

/// The shading normal `n` after the material's bump or normal map (unchanged without one, or
/// without tangents). `variance`, if given, receives the normal map's spread over the
/// footprint (Toksvig): the filtered normal's length ℓ < 1 where the texel normals under the
/// footprint disagree; a von Mises–Fisher lobe with that mean length has concentration
/// κ = ℓ(3 − ℓ²)/(1 − ℓ²), i.e. a variance 1/κ of each tangential component (0 without a
/// normal map).
Vec3<double> perturbed_normal(const World& world, const SurfaceHit& hit, const TexCoords& tc,
                              const MaterialDesc& m, const FilterOptions& options,
                              const Vec3<double>& n, double* variance = nullptr);

}  // namespace dgtex::render::detail
