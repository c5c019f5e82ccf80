#include "dgtex/render/render_scene.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dgtex/render/aov.hpp"
#include "dgtex/render/world.hpp"

namespace dgtex::render {

MemoryEstimate estimate_memory(const Scene& scene, const RenderSettings& settings) {
  MemoryEstimate m;
  std::size_t channels = 3;
  for (const Aov a : settings.aovs)
    channels += aov_channels(a).size();
  m.frame_bytes = 2 * std::size_t(scene.camera.width) * std::size_t(scene.camera.height) *
                  channels * sizeof(float);
  for (const TextureDesc& t : scene.textures)
    if (t.kind != TextureDesc::Kind::image || t.fallback)  // a fallback may be rasterized
      m.procedural_bytes +=
          std::size_t(t.resolution) * std::size_t(t.resolution) * 3 * sizeof(float) * 4 / 3;
  return m;
}

std::size_t memory_budget_bytes() {
  if (const char* mb = std::getenv("DGTEX_MEMORY_BUDGET_MB")) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(mb, &end, 10);
    if (end != mb && *end == '\0' && v > 0 && v < (1ull << 40)) return std::size_t(v) << 20;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  const std::size_t physical = pages > 0 && size > 0 ? std::size_t(pages) * std::size_t(size) : 0;
  return std::max(std::size_t(1) << 30, physical / 2);
}

namespace {

std::string gib(std::size_t bytes) {
  char text[32];
  if (bytes < std::size_t(1) << 30)
    std::snprintf(text, sizeof text, "%.0f MiB", double(bytes) / double(1 << 20));
  else
    std::snprintf(text, sizeof text, "%.1f GiB", double(bytes) / double(std::size_t(1) << 30));
  return text;
}

}  // namespace

SceneRender render_scene(Scene& scene, const SceneOverrides& overrides,
                         const RenderSettings& settings) {
  SceneRender out;
  apply_overrides(scene, overrides);
  if (const MemoryEstimate m = estimate_memory(scene, settings);
      m.total() > memory_budget_bytes()) {
    out.error = scene.source + ": the render would need " + gib(m.total()) + " (the " +
                std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height) +
                " frame with its AOVs " + gib(m.frame_bytes) + ", procedural textures " +
                gib(m.procedural_bytes) + "), over the budget of " + gib(memory_budget_bytes()) +
                (std::getenv("DGTEX_MEMORY_BUDGET_MB") ? " (DGTEX_MEMORY_BUDGET_MB)"
                                                       : " (half this machine's memory)") +
                ": lower the size, the AOVs or the textures' resolution";
    return out;
  }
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
