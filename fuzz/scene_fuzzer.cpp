// libFuzzer target for scene files: arbitrary bytes as scene JSON. Parsing must either fail
// with an error that starts with the source name (and a position) or give a scene that renders
// through render_scene (the CLI's and Python's path) — its image textures pointed at two tiny
// files made once here (a PNG, and a tiled, MIP-mapped .tx read through the tile cache), its
// meshes dropped, its environment replaced by the procedural sky (its fallback), the image
// clamped to 8×6 pixels, max_depth kept up to the format's maximum — with every pixel finite,
// or refused with an error that names the scene (radiance overflowing float, the memory
// budget); never a crash or a sanitizer report.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <unistd.h>

#include "dgtex/render/render_scene.hpp"
#include "dgtex/render/scene_json.hpp"

namespace {

/// The two image files every image texture of a fuzzed scene reads, made once.
struct TextureFiles {
  std::string png, tx;
  TextureFiles() {
    const std::string stem = "/tmp/dgtex-scene-fuzz-" + std::to_string(getpid());
    png = stem + ".png", tx = stem + ".tx";
    dgtex::Image im = dgtex::make_image(12, 10, 3);
    for (std::size_t k = 0; k < im.texels.size(); ++k)
      im.texels[k] = float(k % 7) / 7;
    if (!dgtex::save_image(im, png).empty()) std::abort();
    OIIO::ImageBuf buf(png);
    OIIO::ImageSpec config;
    config.tile_width = config.tile_height = 16;
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, tx, config))
      std::abort();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dgtex::render;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SceneParse p = parse_scene(text, "fuzz.json");
  if (!p.ok()) {
    if (p.error.rfind("fuzz.json", 0) != 0) std::abort();  // errors must name the source
    return 0;
  }
  static const TextureFiles files;
  Scene& s = p.scene;
  int images = 0;
  for (TextureDesc& t : s.textures) {
    if (t.kind == TextureDesc::Kind::image) t.path = images++ % 2 ? files.tx : files.png;
    t.fallback.reset();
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
  s.render.texture_cache_mb = 1;  // the .tx's tiles evicted and read again
  RenderSettings settings;
  settings.threads = 1;
  settings.aovs = {Aov::uv, Aov::jacobian, Aov::sigma, Aov::curvature};
  const SceneRender r = render_scene(s, {}, settings);
  if (!r.ok()) {
    // What may still fail, and must say so naming the scene: radiance past float, the budget.
    if (r.error.rfind("fuzz.json", 0) != 0 || !r.frame.color.texels.empty()) std::abort();
    return 0;
  }
  for (const float v : r.frame.color.texels)
    if (!std::isfinite(v)) std::abort();
  return 0;
}
