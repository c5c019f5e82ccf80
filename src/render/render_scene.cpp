#include "dgtex/render/render_scene.hpp"

#include "dgtex/render/world.hpp"

namespace dgtex::render {

SceneRender render_scene(Scene& scene, const SceneOverrides& overrides,
                         const RenderSettings& settings) {
  SceneRender out;
  apply_overrides(scene, overrides);
  WorldLoad loaded = World::load(scene);
  if (!loaded.ok()) {
    out.error = loaded.error;
    return out;
  }
  const World& world = *loaded.world;
  out.warnings = world.warnings();
  out.frame = render_frame(world, settings);
  out.texture_cache = world.tile_cache_stats();
  for (const std::string& w : world.texture_warnings())
    out.warnings.push_back(w);
  if (const std::vector<std::string> e = world.texture_errors(); !e.empty()) {
    out.error = e[0];
    if (e.size() > 1) out.error += " (and " + std::to_string(e.size() - 1) + " more tiles)";
    out.frame = Frame{};
  }
  return out;
}

}  // namespace dgtex::render
