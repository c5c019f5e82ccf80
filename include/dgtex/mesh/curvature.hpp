// Per-vertex curvature of a triangle mesh from the rate of change of its vertex normals (seed §3,
// completed in formulas.md): per face, the second fundamental form by least squares over the
// three edges, Δn = −Δx·D in the face's frame (Rusinkiewicz 2004, in this library's sign:
// κ > 0 bends towards n); rotated into each vertex's tangent frame and accumulated with Voronoi
// (mixed) area weights (Meyer et al. 2003); then κ1 ≥ κ2, their directions, H and K by the same
// symmetric 2×2 kernel as the analytic Neighborhood.
#pragma once

#include <vector>

#include "dgtex/mesh/mesh.hpp"

namespace dgtex {

struct VertexCurvature {
  double kappa1 = 0, kappa2 = 0;  ///< κ1 ≥ κ2
  Vec3<double> direction1 = Vec3<double>::Zero(), direction2 = Vec3<double>::Zero();
  double mean = 0, gaussian = 0;
  bool valid = false;  ///< false for isolated vertices or all-degenerate neighbourhoods
};

/// Requires normals (uses face-weighted ones if the mesh has none).
std::vector<VertexCurvature> vertex_curvatures(const Mesh& mesh);

}  // namespace dgtex
