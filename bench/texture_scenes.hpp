// The texture-filtering benchmark scenes, computed with the library alone: per pixel, the hit's
// (u, v) and J = ∂(u,v)/∂(i,j) (by the §8 slide of the camera's ray differentials), and the
// exact (u, v) of any sub-pixel point for ground truth by supersampling.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::bench {

struct Lookup {
  int pixel;  ///< row * width + col
  Vec2<float> uv;
  TextureJacobian<float> j;
};

/// A scene: camera + one surface; `uv_at` casts the exact ray through a screen point.
struct Scene {
  std::string name;
  int width = 512, height = 512;
  Camera<double> camera;
  enum class Kind { plane, sphere } kind = Kind::plane;
  Plane<double> plane;
  Sphere<double> sphere;
  Image texture;

  std::optional<Vec2<double>> uv_at(Vec2<double> ij) const;
  /// The pixel centres that hit the surface, with (u, v) and J.
  std::vector<Lookup> lookups() const;
};

inline constexpr const char* kEarthSpherical =
    "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthSpherical.jpg";

/// "checker-plane": a checkerboard plane to the horizon; "grid-plane": a tilted plane with a
/// fine grid; "checker-sphere": a sphere with a latitude/longitude checker; "earth-sphere": the
/// sphere with assimp-testmodels' earthSpherical.jpg (throws if that file is missing).
Scene make_scene(const std::string& name, int texture_size = 1024);

}  // namespace dgtex::bench
