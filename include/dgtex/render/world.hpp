// The renderable world: a Scene with its textures loaded (MIP pyramids and SATs built), its
// meshes loaded into an Embree 3 BVH, and exact ray intersection for the analytic objects
// (plane, sphere, cylinder: closed forms in object space, so a hit's (u,v), tangents and
// curvature come from the foundation's parametric surfaces, not from a tessellation).
//
// Every hit is described by a SurfaceHit (hit.hpp) in world space: the surface's Neighborhood
// and what shading adds to it. Mesh hits use the interpolated vertex normal; their W is the
// shape operator of that normal field over the triangle (its derivative, symmetrised: §3's
// D = −sym(T ∂n/∂(u,v)ᵀ)), so reflected ray differentials follow the smooth normal field the
// reflection itself uses, less its (small) twist.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dgtex/render/hit.hpp"
#include "dgtex/render/scene.hpp"
#include "dgtex/shading/environment.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/tile_cache.hpp"

namespace dgtex::render {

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
  /// The second-moment texture of texture `index` where a material uses it as a normal map
  /// (shading/specular_aa.hpp: normal_map_moments), for specular anti-aliasing; else nullptr.
  const Texture* normal_moments(int index) const;
  /// The scene's environment, loaded; nullptr without one.
  const Environment* environment() const;
  /// L⁻¹ of object `index`'s linear part (x_object = (x_world − t)·L⁻¹).
  const Mat3<double>& object_from_world(int index) const;
  /// Non-fatal notes from loading (e.g. a built-in texture replaced by a procedural one).
  const std::vector<std::string>& warnings() const;
  /// What the texture lookups of the renders so far met, each once: tiles of tiled files that
  /// could not be read (errors: file, level, tile, reason; those lookups read zeros) and UDIM
  /// tiles without a file (warnings).
  std::vector<std::string> texture_errors() const;
  std::vector<std::string> texture_warnings() const;
  /// The tile cache of the scene's tiled textures (render.texture_cache_mb).
  TileCacheStats tile_cache_stats() const;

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
