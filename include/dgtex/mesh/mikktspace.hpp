// MikkTSpace tangents (Mikkelsen 2008; the reference `genTangSpaceDefault` of
// github.com/mmikk/MikkTSpace): the tangent frame that glTF 2.0 prescribes for files without
// TANGENT, and that Blender, Substance and xNormal bake normal maps against.
//
// The result equals the reference's per corner: the same quad split (the shorter UV diagonal),
// the same welding (a corner is identified by its exact position, normal and uv), the same
// groups (the corners of a vertex split by UV orientation, so mirrored UVs get opposite
// tangents at one vertex), the same fill rules for zero-area UVs and degenerate triangles, and
// the same float arithmetic in the same order (this file's source is compiled without FP
// contraction). The reference's quadratic steps (the degenerate-triangle search, the recursion
// around a vertex) are replaced by linear ones that give the same answer, and no recursion
// depth depends on the input.
//
// UVs are dgtex's v-up convention, as MikkTSpace expects them (Blender's). A glTF TANGENT's w is
// the sign computed this way, unchanged (docs/meshes.md, "Tangents").
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dgtex/math/conventions.hpp"
#include "dgtex/mesh/mesh.hpp"

namespace dgtex {

/// MikkTSpace's view of a mesh: per-vertex attributes and faces of 3 or 4 corners that index
/// them. A face {a, b, c, −1} is a triangle; any other face (fewer than 3 corners, or a
/// negative index among the first three) is skipped, as MikkTSpace skips faces that are neither
/// triangles nor quads. Vertices may repeat attributes: corners are welded by value.
struct TangentInput {
  std::span<const Vec3<float>> positions;
  std::span<const Vec3<float>> normals;  ///< as given: not renormalised (MikkTSpace does not)
  std::span<const Vec2<float>> uvs;      ///< v up
  std::span<const std::array<int, 4>> faces;
};

/// One corner's tangent frame.
struct CornerTangent {
  Vec3<float> tangent{1, 0, 0};  ///< unit, ⊥ the corner's normal: MikkTSpace's fvTangent
  float sign = -1;               ///< fSign: bitangent = sign · normal × tangent (v up)
  /// False where no usable face reached the corner (zero-area UVs all around, a face skipped):
  /// the tangent is then MikkTSpace's default (1, 0, 0) with sign −1, as the reference gives.
  /// Also false, with that default, where the reference's arithmetic would not be finite
  /// (coordinates so small that squared lengths underflow): the result is always finite.
  bool derived = false;
};

struct MikkTSpaceResult {
  /// One per corner, face after face: 3 for a triangle, 4 for a quad, none for a skipped face.
  std::vector<CornerTangent> corners;
  std::string error;  ///< names the face or vertex; empty on success
  bool ok() const { return error.empty(); }
};

/// MikkTSpace with the default angular threshold (180°): one tangent per face corner. Errors
/// (sizes that disagree, an index out of range, a non-finite attribute) leave `corners` empty.
MikkTSpaceResult mikktspace(const TangentInput& input);

namespace detail {
/// mikktspace() with the group size up to which every pair of a group's faces is compared
/// (larger groups search a direction grid): for the test that both give the same answer.
MikkTSpaceResult mikktspace(const TangentInput& input, int brute_force_faces);
}  // namespace detail

/// The same for a dgtex mesh, per triangle corner (3 per triangle, in `mesh.triangles` order).
/// The mesh's faces (`Mesh::faces`) go to MikkTSpace as the file listed them, so quads are
/// split as MikkTSpace splits them; a mesh without faces gives its triangles. Attributes are
/// rounded to float, as MikkTSpace takes them. A mesh without normals uses its face-weighted
/// ones; a mesh without uvs gets MikkTSpace's default frame at every corner (derived = false),
/// which is what MikkTSpace gives when every UV area is zero.
MikkTSpaceResult mikktspace_tangents(const Mesh& mesh);

/// A copy of `mesh` with one vertex per distinct (vertex, corner tangent) pair, so that a
/// per-vertex TANGENT attribute can carry per-corner tangents (MikkTSpace splits a vertex where
/// the UV orientation changes around it, and a glTF vertex has one tangent). `tangents` has
/// 3 per triangle (mikktspace_tangents()); `vertex_tangents` receives one (xyz, w) per vertex
/// of the result.
Mesh split_by_corner_tangents(const Mesh& mesh, const std::vector<CornerTangent>& tangents,
                              std::vector<Vec4<double>>& vertex_tangents);

}  // namespace dgtex
