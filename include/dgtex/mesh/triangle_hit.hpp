// A point on a triangle of a mesh as the data path sees it: a Neighborhood (seed §1) of the
// flat triangle with the curvature of its interpolated vertex-normal field (§3: D_ij = −x_i·n_j),
// and the interpolated (shading) normal itself. What a renderer keeps per triangle is the
// TriangleFrame, made once at load; the hit is then a few multiply-adds.
//
// Parameters: the texture's (u, v) when the triangle has usable UVs (tangents by the §2
// solve); otherwise its barycentric coordinates (b1, b2) (tangents = the edges p1 − p0,
// p2 − p0), so that a mesh without UVs still has a normal field, W and curvature, only no
// texture derivatives (`uv_parameters` false).
#pragma once

#include <array>

#include "dgtex/geometry/neighborhood.hpp"

namespace dgtex {

struct TriangleFrame {
  Mat23<double> tangents = Mat23<double>::Zero();  ///< ∂x/∂(parameters)
  Mat23<double> dnormal = Mat23<double>::Zero();   ///< ∂N/∂(parameters), N unnormalised
  Vec3<double> normal = Vec3<double>(0, 0, 1);     ///< unit face normal by the winding
  bool uv_parameters = false;                      ///< parameters are the texture's (u, v)
};

/// The frame of the triangle p (vertex normals n, UVs uv or nullptr).
TriangleFrame triangle_frame(const std::array<Vec3<double>, 3>& p,
                             const std::array<Vec3<double>, 3>& n,
                             const std::array<Vec2<double>, 3>* uv);

struct TriangleHit {
  Neighborhood<double> surface;  ///< at the point; its normal on the shading normal's side
  Vec3<double> shading_normal = Vec3<double>::Zero();  ///< unit interpolated normal
  Vec2<double> uv = Vec2<double>::Zero();              ///< interpolated UVs (zero without UVs)
};

/// The hit at barycentric coordinates (b1, b2) (vertex weights 1 − b1 − b2, b1, b2).
TriangleHit triangle_hit(const TriangleFrame& frame, const std::array<Vec3<double>, 3>& p,
                         const std::array<Vec3<double>, 3>& n,
                         const std::array<Vec2<double>, 3>* uv, double b1, double b2);

}  // namespace dgtex
