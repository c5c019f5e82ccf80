// Private to the renderer: triangle meshes in world space (loaded meshes and the patches'
// tessellations) with what each hit needs precomputed per triangle, and the Embree 3 BVH over
// them.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <string>
#include <vector>

#include "dgtex/mesh/triangle_hit.hpp"

namespace dgtex::render::detail {

struct MeshData {
  int object = -1;
  /// A tessellated parametric patch: only the initial guess of the exact intersection (p, uv,
  /// tri are filled; the shading data come from the patch itself).
  bool patch = false;
  std::vector<Vec3<double>> p, n;
  std::vector<Vec2<double>> uv;
  std::vector<std::array<int, 3>> tri;
  /// The normal-map frame per triangle corner (3 per triangle; empty without UVs): the file's
  /// TANGENT where it has one, else MikkTSpace's — what normal maps are baked against — in
  /// world space: a unit tangent and the sign w, bitangent = w · n × t.
  std::vector<Vec4<double>> corner_tangents;
  std::vector<TriangleFrame> frames;
  std::vector<int> face_material;

  /// Fills frames (and uses flat vertex normals where the mesh has none).
  void prepare();
  /// The hit on triangle `face` at barycentric (b1, b2); shading_tangents: the interpolated
  /// corner tangent and w · n × it (zero without UVs), `sign` the corners' w (0 without).
  TriangleHit hit(int face, double b1, double b2, Mat23<double>& shading_tangents,
                  double& sign) const;
};

/// Where a ray met a mesh: the mesh's index, the triangle, barycentrics and t.
struct MeshRayHit {
  int mesh = -1, face = -1;
  double b1 = 0, b2 = 0, t = 0;
};

class EmbreeScene {
 public:
  EmbreeScene() = default;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  ~EmbreeScene();

  /// Builds the BVH of `meshes` (geometry id = index); returns an error, or empty.
  std::string build(const std::vector<MeshData>& meshes);
  bool empty() const { return scene_ == nullptr; }
  bool intersect(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                 double t_max, MeshRayHit& hit) const;
  bool occluded(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                double t_max) const;

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace dgtex::render::detail
