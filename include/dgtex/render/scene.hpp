// A scene for the renderer, as plain data: what a scene file (docs/scene-format.md) says,
// before any texture or mesh is loaded. Parsing is scene_json.hpp; loading and intersection
// world.hpp; rendering renderer.hpp.
//
// Units and axes: world space is right-handed; the camera's look-at frame follows
// dgtex/math/conventions.hpp (the image's j axis points along −up). Object transforms are
// applied in the order scale, rotate, translate, as row vectors (x_world = x_object·L + t).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dgtex/math/conventions.hpp"
#include "dgtex/render/footprint_model.hpp"
#include "dgtex/texture/filter_options.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::render {

using Color = Vec3<double>;  ///< linear RGB

/// The largest image side (camera width, height; a procedural texture's resolution) and sample
/// count a scene may ask for: the scene parser's, the CLI's and dgtex.render()'s limits.
inline constexpr int kMaxImageSide = 16384;
inline constexpr int kMaxSpp = 65536;

struct CameraDesc {
  enum class Projection { perspective, orthographic };
  Projection projection = Projection::perspective;
  Vec3<double> eye = Vec3<double>(0, 1, 5);
  Vec3<double> target = Vec3<double>(0, 0, 0);
  Vec3<double> up = Vec3<double>(0, 1, 0);
  double fov_y_degrees = 40;  ///< perspective: vertical field of view
  double ortho_height = 4;    ///< orthographic: the image's height in world units
  int width = 640;
  int height = 360;
};

/// A texture: an image file, or a procedural pattern rasterized once at `resolution`² texels
/// and then filtered exactly like an image (so every --filter applies to it).
struct TextureDesc {
  enum class Kind { image, checker, grid };
  std::string name;
  Kind kind = Kind::checker;
  std::string path;  ///< image: resolved against the scene file's directory
  Transfer transfer = Transfer::automatic;
  Wrap wrap = Wrap::repeat;
  int squares = 8;           ///< checker: squares per side; grid: cells per side
  double line_width = 0.05;  ///< grid: line width as a fraction of a cell
  Color color_a = Color(0.85, 0.85, 0.85);
  Color color_b = Color(0.08, 0.08, 0.08);
  int resolution = 1024;
  /// image: when the file is missing, use this procedural texture instead (with a warning);
  /// set only by the built-in scene, so that it renders without assimp-testmodels.
  std::optional<Kind> fallback;
  /// image, a UDIM set (a path with <UDIM>): a lookup in a tile that has no file.
  Color missing_color = Color::Zero();
};

/// How a diffuse material finds its texture coordinates.
enum class Mapping {
  uv,           ///< the surface's own (u,v)
  planar,       ///< §11.5 on the object-space position
  cylindrical,  ///< §11.2
  spherical,    ///< §11.3
  cube,         ///< §11.4
  solid,        ///< a 3-D solid checker on the object-space position (§1.13–1.16)
};

struct MaterialDesc {
  /// glossy: a GGX specular layer over a diffuse base (shading/glossy_brdf.hpp, glTF 2.0's
  /// metallic–roughness model), `color` its base colour.
  enum class Kind { diffuse, mirror, glass, glossy };
  std::string name;
  Kind kind = Kind::diffuse;
  Color color = Color(0.8, 0.8, 0.8);  ///< diffuse albedo (× texture), mirror/glass tint
  int texture = -1;                    ///< index into Scene::textures, −1 for none
  Mapping mapping = Mapping::uv;
  Vec2<double> uv_scale = Vec2<double>(1, 1);  ///< (u,v) ← (u,v)·uv_linear·scale + offset
  Vec2<double> uv_offset = Vec2<double>(0, 0);
  /// A general linear part, from a mesh file's material (glTF KHR_texture_transform; not a
  /// scene key): identity for scene materials.
  Mat2<double> uv_linear = Mat2<double>::Identity();
  double solid_scale = 4;    ///< solid: checker cells per object-space unit
  double ior = 1.5;          ///< glass: index of refraction (outside is 1)
  int bump = -1;             ///< height texture (its luminance), −1 for none
  double bump_scale = 0.01;  ///< height per unit luminance, in object-space units
  int normal_map = -1;       ///< tangent-space normal map, −1 for none
  /// glossy: perceptual roughness r ∈ [0, 1] along the surface's tangent and bitangent
  /// (α = r², as glTF), and metallic ∈ [0, 1]; each × its texture's first channel if given
  /// (filtered by the same footprint as the colour).
  Vec2<double> roughness = Vec2<double>(0.4, 0.4);
  double metallic = 0;
  int roughness_texture = -1;
  int metallic_texture = -1;
  std::optional<FilterOptions> filter;  ///< overrides the render's filter for this material
};

struct ObjectDesc {
  enum class Kind { plane, sphere, cylinder, cone, torus, bilinear_patch, bezier_patch, mesh };
  Kind kind = Kind::sphere;
  std::string name;
  int material = -1;  ///< index into Scene::materials (required)
  /// object → world: x_world = x_object·linear + translation (scale, then rotate)
  Mat3<double> linear = Mat3<double>::Identity();
  Vec3<double> translation = Vec3<double>::Zero();
  double radius = 1;           ///< sphere, cylinder; cone: of the base; torus: the major radius R
  double minor_radius = 0.25;  ///< torus: the tube radius r < R (about the z axis)
  /// cylinder: z ∈ [−height/2, height/2], open ends; cone: base at z = 0, apex at z = height
  double height = 2;
  /// bilinear patch: the corners p00, p10, p01, p11; Bézier patch: the 16 control points
  /// b_ij, i (along u) major; empty: the foundation's defaults (BilinearPatch{},
  /// BezierPatch::example())
  std::vector<Vec3<double>> control;
  Vec2<double> size = Vec2<double>(0, 0);  ///< plane z = 0: extent in x, y; 0 = unbounded
  std::string path;             ///< mesh: OBJ or glTF, resolved against the scene's directory
  bool file_materials = false;  ///< mesh: use the OBJ's MTL diffuse textures per face
  /// mesh: when the file is missing, leave the object out (with a warning) instead of failing;
  /// used by the built-in scene so that it renders without assimp-testmodels
  bool optional = false;
};

struct LightDesc {
  enum class Kind { directional, point };
  Kind kind = Kind::directional;
  Vec3<double> direction = Vec3<double>(-1, -2, -1);  ///< directional: the way light travels
  Vec3<double> position = Vec3<double>(0, 5, 0);      ///< point
  Color color = Color(1, 1, 1);
  double intensity = 1;  ///< directional: irradiance; point: intensity (falls off as 1/r²)
};

/// A distant lat-long HDR environment (shading/environment.hpp): the background, what mirrors,
/// glass and glossy surfaces reflect, and a light.
struct EnvironmentDesc {
  std::string path;      ///< resolved against the scene file's directory
  double rotation = 0;   ///< degrees about +y
  double intensity = 1;  ///< × the map's radiance
  /// Light samples per diffuse or glossy shading point (each one from the map and one from
  /// the BRDF, combined by multiple importance sampling). 0: the map is not a light — it is
  /// seen, mirrors and glass show it, and glossy surfaces reflect it by one filtered lookup
  /// along the mirror direction (no shadowing, no noise); diffuse surfaces get the ambient
  /// term instead.
  int samples = 1;
  /// When the file is missing, a procedural sky instead (with a warning): set only by the
  /// built-in scene, so that it renders without blender-data.
  bool fallback_sky = false;
};

struct RenderDesc {
  int spp = 1;  ///< samples per pixel, stratified on a ⌈√spp⌉² grid
  FilterOptions filter;
  FootprintModel footprint = FootprintModel::differentials;
  int max_depth = 8;                         ///< specular bounces
  Color background = Color(0.55, 0.7, 0.9);  ///< without an environment
  /// Uniform light from every direction on diffuse and glossy surfaces (the radiance of a sky
  /// that casts no shadows); 0 by default when an environment lights the scene.
  Color ambient = Color(0.15, 0.15, 0.18);
  /// Glossy highlights widened by the normal's spread over the pixel footprint
  /// (shading/specular_aa.hpp); false: plain roughness, for comparison.
  bool specular_aa = true;
  /// The tile cache's budget for tiled texture files (.tx; texture_file.hpp), MiB: tiles are
  /// read as lookups touch them and evicted least recently used.
  int texture_cache_mb = 1024;
  /// The most texels an image texture (or the environment) read whole may have, all its
  /// levels together (image.hpp's kMaxTextureTexels; 1 … kMaxTextureTexelsLimit).
  long long max_texture_texels = static_cast<long long>(kMaxTextureTexels);
};

/// texture_cache_mb's range (1 MiB to 1 TiB).
inline constexpr int kMaxTextureCacheMb = 1 << 20;

struct Scene {
  std::string source;  ///< the file it came from ("<built-in>" for the default scene)
  CameraDesc camera;
  RenderDesc render;
  std::vector<TextureDesc> textures;
  std::vector<MaterialDesc> materials;
  std::vector<ObjectDesc> objects;
  std::vector<LightDesc> lights;
  std::optional<EnvironmentDesc> environment;
};

}  // namespace dgtex::render
