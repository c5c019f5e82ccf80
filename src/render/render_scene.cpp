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
  out.warnings = loaded.world->warnings();
  out.frame = render_frame(*loaded.world, settings);
  return out;
}

}  // namespace dgtex::render
