// The renderable world: a Scene with its textures loaded (MIP pyramids and SATs built), its
// meshes loaded into an Embree 3 BVH, and exact ray intersection for the analytic objects
// (plane, sphere, cylinder: closed forms in object space, so a hit's (u,v), tangents and
// curvature come from the foundation's parametric surfaces, not from a tessellation).
//
// Every hit is described by a SurfaceHit in world space: what texture filtering (the surface's
// (u,v) and tangents) and specular wavefront tracing (the normal and its derivative W, §12)
// need. Mesh hits use the interpolated vertex normal; their W is the derivative of that
// interpolated normal over the triangle, so reflected ray differentials follow the same smooth
// normal field the reflection itself uses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dgtex/render/scene.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/wavefront/interface.hpp"

namespace dgtex::render {

struct SurfaceHit {
  double t = 0;       ///< ray parameter (the ray's direction is unit: a distance)
  int object = -1;    ///< index into Scene::objects
  int material = -1;  ///< index into World::materials()
  Vec3<double> position = Vec3<double>::Zero();
  Vec3<double> object_position = Vec3<double>::Zero();   ///< for the §11 maps and solid textures
  Vec3<double> geometric_normal = Vec3<double>::Zero();  ///< unit; outward on closed shapes
  Vec3<double> shading_normal = Vec3<double>::Zero();    ///< unit, same side as geometric
  Mat3<double> dndx = Mat3<double>::Zero();  ///< W: d(shading normal) = dx·W, tangent dx
  Vec2<double> uv = Vec2<double>::Zero();    ///< the surface's own parametrization
  /// x_u, x_v w.r.t. that (u,v) (§1.4; meshes: the face's §2 solve, exact for the triangle)
  Mat23<double> tangents = Mat23<double>::Zero();
  bool has_tangents = false;  ///< false at poles, apexes, zero-area UVs, meshes without UVs
  /// A tangent frame for normal maps (meshes: the §2 per-vertex tangents, interpolated)
  Mat23<double> shading_tangents = Mat23<double>::Zero();
  double gaussian_curvature = 0;
  double mean_curvature = 0;

  /// The §12 interface oriented to face a ray travelling along `direction`.
  Interface<double> interface(const Vec3<double>& direction) const;
};

struct WorldLoad;

class World {
 public:
  /// Loads every texture and mesh of `scene`; errors name the file (and scene element).
  static WorldLoad load(const Scene& scene);

  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  /// The closest hit with t in (t_min, t_max) of the ray origin + t·direction (unit).
  bool intersect(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                 double t_max, SurfaceHit& hit) const;
  /// Whether anything blocks the segment (t_min, t_max).
  bool occluded(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                double t_max) const;

  const Scene& scene() const;
  /// The scene's materials, then one per (mesh, file material) pair.
  const std::vector<MaterialDesc>& materials() const;
  const Texture& texture(int index) const;
  /// Non-fatal notes from loading (e.g. a built-in texture replaced by a procedural one).
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct WorldLoad {
  std::unique_ptr<World> world;
  std::string error;
  bool ok() const { return error.empty(); }
};

/// A procedural texture rasterized as the renderer uses it (exposed for tests and tools).
Image rasterize(const TextureDesc& t);

}  // namespace dgtex::render
