// Private to the renderer: the integrator — radiance along a ray with its differentials through
// mirrors and glass to diffuse shading — and what it reports for the AOVs.
#pragma once

#include <limits>

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/footprint.hpp"
#include "dgtex/render/aov.hpp"
#include "dgtex/render/world.hpp"

namespace dgtex::render::detail {

/// What the AOVs report for one pixel (see Aov).
struct PathAov {
  bool textured = false;  ///< a diffuse surface was reached
  Vec2<double> uv = Vec2<double>::Zero();
  Footprint<double> footprint;  ///< J there (invalid: no derivatives)
  double lod = 0;
  bool primary = false;  ///< anything was hit
  Vec3<double> normal = Vec3<double>::Zero();
  double depth = std::numeric_limits<double>::infinity();
  double gaussian = 0, mean = 0;
};

/// Writes the requested AOVs of one pixel as consecutive floats (aov_channels() order).
void write_aov(const PathAov& a, const std::vector<Aov>& aovs, float* out);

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
