// Triangle meshes (seed §2, §3): one index stream — a vertex is a unique (position, normal, uv)
// combination, so vertices on UV seams and creases are split as the attributes require —
// loaded from OBJ (tinyobjloader), glTF (tinygltf) or PLY (polygons are fan-triangulated, so the
// §2 tangents vary over a polygon as the seed suggests) or generated from a parametric surface
// for ground truth.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dgtex/math/conventions.hpp"

namespace dgtex {

struct Mesh {
  std::vector<Vec3<double>> positions;
  std::vector<Vec3<double>> normals;  ///< per vertex; empty if the source had none
  std::vector<Vec2<double>> uvs;      ///< per vertex; empty if the source had none
  std::vector<std::array<int, 3>> triangles;
  /// The faces as the file listed them, for tangent generators that work on polygons
  /// (MikkTSpace splits a quad by its own rule): up to four vertex indices in file order, a
  /// triangle with [3] = −1; polygons of more than four corners are listed as the triangles of
  /// their fan. `triangle_faces[t]` is the face that triangle t came from. Both empty when the
  /// source has triangles only (glTF, generated meshes): each triangle is then its own face.
  /// Faces keep what the triangles drop (a face with a repeated vertex).
  std::vector<std::array<int, 4>> faces;
  std::vector<int> triangle_faces;
  /// Tangents stored in the source file (glTF TANGENT: unit xyz and the bitangent sign w in
  /// glTF's t-down UV convention), for comparison; empty otherwise.
  std::vector<Vec4<double>> file_tangents;
  /// Materials named by the file (OBJ: its MTL library), with the diffuse texture's path
  /// resolved against the file's directory (empty if none); and per triangle the index into
  /// `materials`, or −1. Both empty when the file names no materials.
  struct Material {
    std::string name;
    std::string diffuse_texture;
    /// The texture's own transform of (u,v) (glTF's KHR_texture_transform, converted to
    /// dgtex's v-up (u,v), conventions.hpp): uv′ = uv·uv_linear + uv_offset. Identity for OBJ.
    Mat2<double> uv_linear = Mat2<double>::Identity();
    Vec2<double> uv_offset = Vec2<double>::Zero();
  };
  std::vector<Material> materials;
  std::vector<int> face_materials;

  std::size_t vertex_count() const { return positions.size(); }
};

struct MeshLoad {
  Mesh mesh;
  std::string error;  ///< "file:line: what" or "file: what"; empty on success
  bool ok() const { return error.empty(); }
};

/// Reads an OBJ file. Errors (missing file, malformed lines, out-of-range indices, NaN
/// coordinates, no faces) name the file and, where tinyobjloader reports it, the line.
MeshLoad load_obj(const std::string& path);

/// Reads a glTF 2.0 file (.gltf or .glb, tinygltf): every triangle primitive of every mesh,
/// concatenated, in mesh-local coordinates (node transforms are not applied). FLOAT
/// attributes; uint8/16/32 indices. glTF's texture t runs down, so v = 1 − t.
MeshLoad load_gltf(const std::string& path);

/// Writes `mesh` as glTF 2.0 (.gltf with embedded buffers, or .glb) with POSITION, NORMAL,
/// TEXCOORD_0 (t = 1 − v) and, if given (one per vertex), TANGENT. Returns an error message
/// naming the file, or an empty string.
std::string save_gltf(const Mesh& mesh, const std::vector<Vec4<double>>& tangents,
                      const std::string& path);

/// Reads a PLY file (ASCII or binary): the vertex element's x y z, nx ny nz and texture
/// coordinates (s t, u v, texture_u texture_v or texture_s texture_t; v up, as in OBJ), and the
/// face element's vertex_indices, polygons fan-triangulated. Other elements and properties are
/// skipped. Errors name the file and the header line of the element, and for the data the
/// line (ASCII) or byte offset (binary).
MeshLoad load_ply(const std::string& path);

/// A per-vertex column for save_ply(): a property name and one value per vertex.
struct PlyColumn {
  std::string name;
  std::vector<double> values;
};

/// Writes `mesh` as ASCII PLY, atomically: x y z, then each column as a float property, then
/// (if given, one per vertex) uchar red green blue, then the triangles. `comment` goes in the
/// header. An error naming the file (or the column whose size does not match), or empty.
std::string save_ply(const std::string& path, const Mesh& mesh,
                     const std::vector<PlyColumn>& columns,
                     const std::vector<std::array<std::uint8_t, 3>>& colours = {},
                     const std::string& comment = "");

/// Reads OBJ, glTF or PLY by the file extension.
MeshLoad load_mesh(const std::string& path);

/// Validates a mesh: every index in range, every coordinate finite, no triangle with a
/// repeated vertex index. Returns an error naming the element, or an empty string.
std::string validate(const Mesh& mesh);
/// validate(), and that every position, normal and uv survives float — the precision the glTF
/// and PLY writers store — neither overflowing nor flushed to 0 (1e-200 would be written as 0).
std::string validate_for_float(const Mesh& mesh);

/// Area-weighted vertex normals from the faces (for meshes that have none).
std::vector<Vec3<double>> face_weighted_normals(const Mesh& mesh);

}  // namespace dgtex
