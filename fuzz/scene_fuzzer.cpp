// libFuzzer target for scene files: arbitrary bytes as scene JSON. Parsing must either fail
// with an error that starts with the source name (and a position) or give a scene that loads
// and renders — its image textures replaced by small procedural ones, its meshes dropped and
// its environment replaced by the procedural sky (its fallback), so that no file is read, and
// the image clamped to 8×6 pixels — with no NaN in any pixel, never a crash or a sanitizer
// report.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dgtex::render;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SceneParse p = parse_scene(text, "fuzz.json");
  if (!p.ok()) {
    if (p.error.rfind("fuzz.json", 0) != 0) std::abort();  // errors must name the source
    return 0;
  }
  Scene& s = p.scene;
  for (TextureDesc& t : s.textures) {
    if (t.kind == TextureDesc::Kind::image) t.kind = TextureDesc::Kind::checker;
    t.resolution = std::min(t.resolution, 16);
  }
  std::erase_if(s.objects, [](const ObjectDesc& o) { return o.kind == ObjectDesc::Kind::mesh; });
  if (s.environment) {
    s.environment->path = "/nonexistent/fuzz-sky.exr";  // → the procedural sky
    s.environment->fallback_sky = true;
    s.environment->samples = std::min(s.environment->samples, 2);
  }
  s.camera.width = std::min(s.camera.width, 8);
  s.camera.height = std::min(s.camera.height, 6);
  s.render.spp = std::min(s.render.spp, 4);
  s.render.max_depth = std::min(s.render.max_depth, 6);
  const WorldLoad w = World::load(s);
  if (!w.ok()) std::abort();  // nothing left to fail on: no files are read
  RenderSettings settings;
  settings.threads = 1;
  settings.aovs = {Aov::uv, Aov::jacobian, Aov::sigma, Aov::curvature};
  const Frame f = render_frame(*w.world, settings);
  for (const float v : f.color.texels)
    if (std::isnan(v)) std::abort();
  return 0;
}
