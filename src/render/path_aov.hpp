// Private to the renderer: what one pixel reports for the AOVs (aov.hpp), filled by the
// integrator and written out by aov.cpp.
#pragma once

#include <limits>
#include <vector>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/render/aov.hpp"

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

}  // namespace dgtex::render::detail
