// Private to the renderer: the integrator — radiance along a ray with its differentials through
// mirrors and glass to diffuse shading, filling the pixel's AOV record on the way.
#pragma once

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/render/world.hpp"
#include "path_aov.hpp"

namespace dgtex::render::detail {

class Integrator {
 public:
  explicit Integrator(const World& world) : world_(world), scene_(world.scene()) {}

  /// The radiance arriving along `ray` (depth: specular events so far; weight: the path's
  /// throughput, which prunes faint glass branches). `aov`, if given, is filled on the way.
  Color radiance(const RayDifferentials<double>& ray, int depth, double weight, PathAov* aov) const;

 private:
  const World& world_;
  const Scene& scene_;

  Color shade_diffuse(const SurfaceHit& hit, const RayDifferentials<double>& at,
                      const MaterialDesc& m, PathAov* aov) const;
};

}  // namespace dgtex::render::detail
