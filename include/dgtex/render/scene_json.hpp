// Scene files: JSON (nlohmann-json), documented in docs/scene-format.md.
//
// Errors name the file, line and column and say what was expected, e.g.
//   scenes/x.json:12:7: objects[1].radius: expected a positive number, got -1
// Unknown keys are errors (a typo must not silently fall back to a default).
#pragma once

#include <string>
#include <string_view>

#include "dgtex/render/scene.hpp"

namespace dgtex::render {

struct SceneParse {
  Scene scene;
  std::string error;  ///< "file:line:column: path: what"; empty on success
  bool ok() const { return error.empty(); }
};

/// Parses scene text. `source` names it in errors; relative paths inside resolve against
/// `base_dir` (empty: the current directory). Never throws.
SceneParse parse_scene(std::string_view text, const std::string& source,
                       const std::string& base_dir = {});

/// Reads and parses a scene file.
SceneParse load_scene(const std::string& path);

/// The built-in default scene (docs/scene-format.md shows it; `dgtex render --print-scene`):
/// a checkerboard plane to the horizon, a mirror and a glass sphere, the earth through the
/// spherical and the cylindrical map, and the textured spider mesh, from Debian's
/// assimp-testmodels when installed (procedural stand-ins, with a warning, when not).
std::string_view default_scene_json();
SceneParse default_scene();

}  // namespace dgtex::render
