// Writes the renderer's figures for docs/render.md: the built-in scene (EWA, 1 spp), and a
// side-by-side crop — bilinear | EWA | 256-spp box-filtered reference — magnified 2× with
// nearest-neighbour, with each crop's PSNR against the reference printed (in linear RGB).
// Usage: dgtex_render_figures OUTPUT_DIR
#include <cmath>
#include <cstdio>
#include <string>

#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"

using namespace dgtex;
using namespace dgtex::render;

namespace {

Frame render_with(Filter filter, int spp, const std::optional<std::array<int, 4>>& window) {
  SceneParse p = default_scene();
  p.scene.render.filter.filter = filter;
  p.scene.render.spp = spp;
  const WorldLoad w = World::load(p.scene);
  if (!w.ok()) {
    std::fprintf(stderr, "%s\n", w.error.c_str());
    std::exit(1);
  }
  RenderSettings s;
  s.window = window;
  s.progress = true;
  return render_frame(*w.world, s);
}

double psnr(const Image& a, const Image& b, const std::array<int, 4>& r) {
  double se = 0;
  int n = 0;
  for (int y = r[1]; y < r[3]; ++y)
    for (int x = r[0]; x < r[2]; ++x)
      for (int c = 0; c < 3; ++c, ++n) {
        const double d = double(std::min(a.at(x, y, c), 1.0f)) - std::min(b.at(x, y, c), 1.0f);
        se += d * d;
      }
  return 10 * std::log10(n / se);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const Frame ewa = render_with(Filter::ewa, 1, std::nullopt);
  if (const std::string e = save_frame(ewa, dir + "/default-scene.png"); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 1;
  }
  const Frame bilinear = render_with(Filter::bilinear, 1, std::nullopt);
  const std::array<int, 4> crop = {120, 200, 440, 400};  // the mirror ball and the horizon
  const Frame reference = render_with(Filter::bilinear, 256, crop);
  const int cw = crop[2] - crop[0], ch = crop[3] - crop[1], zoom = 2, gap = 4;
  Frame side;
  side.color = make_image(3 * cw * zoom + 2 * gap, ch * zoom, 3);
  const Image* panels[3] = {&bilinear.color, &ewa.color, &reference.color};
  for (int p = 0; p < 3; ++p)
    for (int y = 0; y < ch * zoom; ++y)
      for (int x = 0; x < cw * zoom; ++x)
        for (int c = 0; c < 3; ++c)
          side.color.at(p * (cw * zoom + gap) + x, y, c) =
              panels[p]->at(crop[0] + x / zoom, crop[1] + y / zoom, c);
  if (const std::string e = save_frame(side, dir + "/bilinear-ewa-reference.png"); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 1;
  }
  std::printf("crop [%d,%d)x[%d,%d): PSNR vs 256-spp reference: bilinear %.2f dB, ewa %.2f dB\n",
              crop[0], crop[2], crop[1], crop[3], psnr(bilinear.color, reference.color, crop),
              psnr(ewa.color, reference.color, crop));
  std::printf("full frame: ewa %.2f s, bilinear %.2f s\n", ewa.seconds, bilinear.seconds);
  return 0;
}
