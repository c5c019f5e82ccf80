#include "dgtex/render/render_scene.hpp"

#include <cmath>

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
  // Colours within the scene format's ranges can still multiply past float (a mirror of colour
  // 10⁹ seen in a mirror, 64 bounces deep): a pixel that is not finite is refused, not written.
  const Image& c = out.frame.color;
  std::size_t bad = 0, first = 0;
  for (std::size_t k = 0; k < c.texels.size(); ++k)
    if (!std::isfinite(c.texels[k]) && bad++ == 0) first = k / std::size_t(c.channels);
  if (bad > 0) {
    const int w = c.width > 0 ? c.width : 1;
    out.error = scene.source + ": the radiance of " + std::to_string(bad) +
                " pixel channels overflowed float (the first at pixel (" +
                std::to_string(int(first) % w) + ", " + std::to_string(int(first) / w) +
                ")): colours and intensities above 1 multiply at every bounce (lower them, or "
                "render.max_depth)";
    out.frame = Frame{};
    return out;
  }
  if (const std::vector<std::string> e = world.texture_errors(); !e.empty()) {
    out.error = e[0];
    if (e.size() > 1) out.error += " (and " + std::to_string(e.size() - 1) + " more tiles)";
    out.frame = Frame{};
  }
  return out;
}

}  // namespace dgtex::render
