// A parsed scene rendered as `dgtex render` and dgtex.render() both render it: the overrides
// applied (to the scene itself, so the caller can report what was rendered), the world loaded,
// the frame rendered. The one sequence, so that the two cannot drift apart.
#pragma once

#include <string>
#include <vector>

#include "dgtex/render/overrides.hpp"
#include "dgtex/render/renderer.hpp"
#include "dgtex/texture/tile_cache.hpp"

namespace dgtex::render {

struct SceneRender {
  Frame frame;
  /// The world's non-fatal notes (World::warnings()), then what the lookups warned of
  /// (World::texture_warnings(): a UDIM tile without a file).
  std::vector<std::string> warnings;
  /// Loading failed ("file: what"), a pixel's radiance overflowed float, or a tiled texture's
  /// tile could not be read during the render (World::texture_errors(): the frame would show
  /// zeros there) — the frame is then not returned; empty on success.
  std::string error;
  TileCacheStats texture_cache;  ///< the scene's tile cache after the render
  bool ok() const { return error.empty(); }
};

/// apply_overrides(scene, overrides), World::load, render_frame(world, settings), and the
/// texture lookups' errors and warnings.
SceneRender render_scene(Scene& scene, const SceneOverrides& overrides,
                         const RenderSettings& settings);

}  // namespace dgtex::render
