// Private: the per-vertex normals the mesh algorithms (§2 tangents, §3 curvature) work from.
#pragma once

#include <vector>

#include "dgtex/mesh/mesh.hpp"

namespace dgtex::detail {

/// The mesh's own normals when it has one per vertex (not copied), else its area-weighted face
/// normals, computed into `storage`.
inline const std::vector<Vec3<double>>& vertex_normals(const Mesh& m,
                                                       std::vector<Vec3<double>>& storage) {
  if (m.normals.size() == m.positions.size()) return m.normals;
  storage = face_weighted_normals(m);
  return storage;
}

}  // namespace dgtex::detail
