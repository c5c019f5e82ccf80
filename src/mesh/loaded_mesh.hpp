// Private: the steps every mesh loader (OBJ, glTF, PLY) ends with, written once.
#pragma once

#include <string>

#include "dgtex/mesh/mesh.hpp"

namespace dgtex::detail {

/// Drops faces with a repeated vertex (degenerate polygons in the file, with their material
/// entries), validates the rest (an error is prefixed by `path`), normalises the normals and
/// replaces missing or zero ones by the area-weighted face normals.
void finish_loaded_mesh(MeshLoad& out, const std::string& path);

}  // namespace dgtex::detail
