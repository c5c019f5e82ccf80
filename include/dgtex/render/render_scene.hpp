// A parsed scene rendered as `dgtex render` and dgtex.render() both render it: the overrides
// applied (to the scene itself, so the caller can report what was rendered), the world loaded,
// the frame rendered. The one sequence, so that the two cannot drift apart.
#pragma once

#include <string>
#include <vector>

#include "dgtex/render/overrides.hpp"
#include "dgtex/render/renderer.hpp"

namespace dgtex::render {

struct SceneRender {
  Frame frame;
  std::vector<std::string> warnings;  ///< the world's non-fatal notes (World::warnings())
  std::string error;                  ///< loading failed ("file: what"); empty on success
  bool ok() const { return error.empty(); }
};

/// apply_overrides(scene, overrides), World::load, render_frame(world, settings).
SceneRender render_scene(Scene& scene, const SceneOverrides& overrides,
                         const RenderSettings& settings);

}  // namespace dgtex::render
