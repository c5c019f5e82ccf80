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

/// The memory a render of `scene` will take before its textures' files are read: the frame
/// (colour, AOVs, and the interleaved copy save_frame writes from) and the procedural textures
/// (each raster with its pyramid, 4/3 of it).
struct MemoryEstimate {
  std::size_t frame_bytes = 0, procedural_bytes = 0;
  std::size_t total() const { return frame_bytes + procedural_bytes; }
};
MemoryEstimate estimate_memory(const Scene& scene, const RenderSettings& settings);

/// What render_scene() lets a render take: half the machine's physical memory (at least 1 GiB),
/// so that an image asked for at 16384² with every AOV is refused up front, not an allocation
/// that fails — or swaps — minutes in. The environment variable DGTEX_MEMORY_BUDGET_MB (a
/// positive whole number) sets it instead.
std::size_t memory_budget_bytes();

/// apply_overrides(scene, overrides), the memory estimate against the budget, World::load,
/// render_frame(world, settings), and the texture lookups' errors and warnings.
SceneRender render_scene(Scene& scene, const SceneOverrides& overrides,
                         const RenderSettings& settings);

}  // namespace dgtex::render
