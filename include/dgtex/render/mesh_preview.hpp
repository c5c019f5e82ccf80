// A quick picture of a mesh with per-vertex colours (e.g. `dgtex curvature --png`): an
// orthographic, z-buffered view from direction (1, −1.5, 1), each pixel the barycentric blend of
// its vertex colours, lit by the interpolated normal.
#pragma once

#include <vector>

#include "dgtex/mesh/mesh.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::render {

/// `size`² RGB, linear; colours are sRGB-encoded in [0, 1] (one per vertex). Pixels no
/// triangle covers are black. Uses the mesh's normals, or face-weighted ones if it has none.
Image mesh_preview(const Mesh& mesh, const std::vector<Vec3<double>>& colours, int size = 512);

}  // namespace dgtex::render
