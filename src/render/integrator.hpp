// Private to the renderer: the integrator — radiance along a ray with its differentials through
// mirrors and glass to diffuse and glossy shading, filling the pixel's AOV record on the way.
#pragma once

#include <cstdint>

#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/render/world.hpp"
#include "dgtex/wavefront/ray_cone.hpp"
#include "path_aov.hpp"

namespace dgtex::render::detail {

/// A path's ray with its footprint in each model: the ray differentials (which also carry the
/// exact ray) and the ray cone; the scene's FootprintModel picks which one a lookup uses.
struct PathRay {
  RayDifferentials<double> ray;
  RayCone<double> cone;
  double subpixel = 1;  ///< the sample's share of the pixel's width (1/⌈√spp⌉)
  /// > 0: the ray was drawn from a glossy BRDF with this density (no footprint; where it
  /// escapes, the environment's radiance takes its multiple-importance weight). < 0: such a
  /// ray after a mirror or glass, which environment sampling cannot reach (its weight is 1).
  double bsdf_pdf = 0;
};

/// A 32-bit integer hash (Wellons' lowbias32): the renderer's per-pixel jitter and the
/// samplers' streams, deterministic whatever the thread schedule.
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
/// A hash's top 24 bits as a uniform number in [0, 1).
inline double unit_interval(std::uint32_t h) {
  return (h >> 8) * (1.0 / 16777216.0);
}

/// A pixel sample's stream of uniform numbers in [0, 1): counter-based (a hash of the pixel,
/// the sample and a running count), so that a render does not depend on the thread schedule.
class Sampler {
 public:
  explicit Sampler(std::uint32_t seed) : seed_(seed) {}
  double next();

 private:
  std::uint32_t seed_, count_ = 0;
};

class Integrator {
 public:
  /// `camera`: the scene's, for the camera-only footprint model.
  Integrator(const World& world, const Camera<double>& camera);

  /// The primary ray through screen point ij, its footprint that of a sub-pixel 1/n of the
  /// pixel across.
  PathRay camera_ray(const Vec2<double>& ij, int n) const;

  /// The radiance arriving along `ray` (depth: specular events so far; weight: the path's
  /// throughput, which prunes faint glass branches). `aov`, if given, is filled on the way.
  Color radiance(const PathRay& ray, int depth, double weight, Sampler& rng, PathAov* aov) const;

 private:
  const World& world_;
  const Scene& scene_;
  const Camera<double>& camera_;
  RayCone<double> camera_cone_;  ///< the camera's pixel cone, for the camera-only model
  Vec3<double> eye_, forward_;   ///< the centre ray's origin and direction

  /// Diffuse and glossy surfaces: textures over the footprint, point and directional lights,
  /// the ambient term and the environment as a light.
  Color shade_surface(const SurfaceHit& hit, const PathRay& at, const MaterialDesc& m, int depth,
                      double weight, Sampler& rng, PathAov* aov) const;
  /// What a ray that hits nothing sees: the background, or the environment — filtered over the
  /// ray's direction footprint, or (a BRDF-drawn ray) its texel with the MIS weight.
  Color miss(const PathRay& ray) const;
  /// A bundle's reflection and refraction: Igehy's law, or §12's curvature-tensor one for
  /// FootprintModel::wavefront.
  RayDifferentials<double> reflect_bundle(const RayDifferentials<double>& at,
                                          const Interface<double>& s) const;
  RayDifferentials<double> refract_bundle(const RayDifferentials<double>& at,
                                          const Interface<double>& s, double eta_i,
                                          double eta_t) const;
  /// ∂direction/∂(i,j) of the scene's footprint model (for environment lookups).
  Mat23<double> direction_footprint(const PathRay& ray) const;
  /// The differentials whose slide gives the model's footprint at the diffuse hit x.
  RayDifferentials<double> footprint_ray(const PathRay& at, const Vec3<double>& x) const;
};

}  // namespace dgtex::render::detail
