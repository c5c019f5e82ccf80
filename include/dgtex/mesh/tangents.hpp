// Texture tangents of a triangle mesh (seed §2).
//
// Per face: the reduced 2×2 solve [x_u; x_v] = ΔU⁻¹ ΔP with rows differenced against vertex 2.
// Per vertex: the incident faces' unit tangent directions averaged with **corner-angle
// weights** (like MikkTSpace and angle-weighted normals: independent of how finely the
// neighbourhood is triangulated), at the equally weighted mean of their lengths — so one face's
// long x_u does not outvote the others' directions — then made consistent with the vertex
// normal by the seed's correction
// t′ = |t|²/|n×t|² (n×t)×n — which keeps t′·t = |t|², so the lengths (needed for bump-map
// scaling) survive — for x_u and x_v alike; the handedness sign is sign((n × x_u′)·x_v′), −1 for
// mirrored UVs.
// Fallbacks (flagged, never NaN): faces with zero-area UVs or zero area contribute nothing; a
// vertex left without a contribution gets an orthonormal frame ⊥ n of unit length.
#pragma once

#include <vector>

#include "dgtex/math/status.hpp"
#include "dgtex/mesh/mesh.hpp"

namespace dgtex {

struct FaceTangents {
  Mat23<double> dpduv = Mat23<double>::Zero();  ///< rows x_u, x_v
  Status status = Status::ok;                   ///< singular for zero-area UVs
};

/// The §2 solve for one triangle.
FaceTangents face_tangents(const Vec3<double> p[3], const Vec2<double> uv[3]);

/// The same solve for any 3-vector f linear over the triangle (positions: face_tangents();
/// vertex normals: the interpolated normal's derivative): rows ∂f/∂u, ∂f/∂v.
FaceTangents face_derivatives(const Vec2<double> uv[3], const Vec3<double> f[3]);

struct VertexTangent {
  Vec3<double> dpdu = Vec3<double>::Zero();  ///< x_u′, ⊥ n, length kept
  Vec3<double> dpdv = Vec3<double>::Zero();  ///< x_v′, ⊥ n, length kept
  double sign = 1;                           ///< handedness: −1 where the UVs are mirrored
  bool fallback = false;                     ///< no usable face: an arbitrary unit frame ⊥ n
};

/// Per-vertex tangents. Uses the mesh's normals (or face-weighted ones if it has none); a mesh
/// without UVs gets fallback frames everywhere.
std::vector<VertexTangent> vertex_tangents(const Mesh& mesh);

/// MikkTSpace's per-vertex layout: unit tangent xyz and the bitangent sign w
/// (bitangent = w · n × t, along +v), in this library's v-up UV convention. This is also a glTF
/// TANGENT as written: glTF's normal textures have +Y up in the image, which is +v = −t, so w
/// is the v-up sign unchanged (docs/mesh.md, "Tangents").
Vec4<double> mikktspace_layout(const VertexTangent& t);

}  // namespace dgtex
