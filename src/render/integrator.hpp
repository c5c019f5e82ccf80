// Private to the renderer: the integrator — radiance along a ray with its differentials through
// mirrors and glass to diffuse shading, filling the pixel's AOV record on the way.
#pragma once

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
  Color radiance(const PathRay& ray, int depth, double weight, PathAov* aov) const;

 private:
  const World& world_;
  const Scene& scene_;
  const Camera<double>& camera_;
  RayCone<double> camera_cone_;  ///< the camera's pixel cone, for the camera-only model
  Vec3<double> eye_, forward_;   ///< the centre ray's origin and direction

  Color shade_diffuse(const SurfaceHit& hit, const PathRay& at, const MaterialDesc& m,
                      PathAov* aov) const;
  /// The differentials whose slide gives the model's footprint at the diffuse hit x.
  RayDifferentials<double> footprint_ray(const PathRay& at, const Vec3<double>& x) const;
};

}  // namespace dgtex::render::detail
