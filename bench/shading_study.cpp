// The shading study (docs/shading.md, bench/RESULTS.md): scenes/glossy.json at 1 spp with and
// without specular anti-aliasing against the same program's 1024-spp reference (anti-aliasing
// off, every lookup point-sampled: bilinear at level 0, so that it converges to the true pixel
// integral of the normal map's ribs — a footprint-filtered normal map would average them within
// each sample, and supersampling would converge to that flattened floor instead), the samples
// per pixel plain shading needs to reach the anti-aliased PSNR, the cost of anti-aliasing per
// frame, and the figures: side-by-side crops.
//
// PSNR is over linear RGB with peak 1 (highlights above 1 count in full). The renders take
// `env` environment samples per shading point (0: the environment as lookups, no Monte Carlo
// noise; 1; 16: the scene's) — a sampled environment's expectation does not depend on the
// count, so 1 and 16 share a reference; 0 has its own.
//
// Usage: dgtex_shading_study SCENE [FIGURE_DIR]   (SCENE: scenes/glossy.json)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"

using namespace dgtex;
using namespace dgtex::render;

namespace {

constexpr int kWidth = 192, kHeight = 108;

/// Linear RGB, peak 1; `display`: both clamped to [0, 1] first (what an 8-bit picture shows:
/// a glint of 50 counts as 1).
double psnr(const Image& a, const Image& b, bool display = false) {
  double se = 0;
  for (std::size_t k = 0; k < a.texels.size(); ++k) {
    double x = a.texels[k], y = b.texels[k];
    if (display) x = std::clamp(x, 0.0, 1.0), y = std::clamp(y, 0.0, 1.0);
    se += (x - y) * (x - y);
  }
  return 10 * std::log10(1 / (se / double(a.texels.size())));
}

double mean_luminance(const Image& im) {
  double s = 0;
  for (std::size_t k = 0; k < im.texels.size(); k += 3)
    s += 0.2126 * im.texels[k] + 0.7152 * im.texels[k + 1] + 0.0722 * im.texels[k + 2];
  return s / double(im.texels.size() / 3);
}

struct Run {
  Image image;
  double seconds;
};

/// `point`: every lookup bilinear at level 0 (no footprint anywhere): with many samples, the
/// true pixel integral of the textures and normal maps.
Run render_with(const Scene& base, bool aa, int spp, int env_samples, int repeats = 1,
                bool point = false) {
  Scene s = base;
  if (point) {
    s.render.filter.filter = Filter::bilinear;
    for (MaterialDesc& m : s.materials)
      if (m.filter) m.filter->filter = Filter::bilinear;
  }
  s.render.specular_aa = aa;
  s.render.spp = spp;
  s.environment->samples = env_samples;
  const WorldLoad w = World::load(s);
  if (!w.ok()) {
    std::fprintf(stderr, "%s\n", w.error.c_str());
    std::exit(1);
  }
  std::vector<double> times;
  Run r;
  for (int k = 0; k < repeats; ++k) {
    Frame f = render_frame(*w.world);
    times.push_back(f.seconds);
    r.image = std::move(f.color);
  }
  std::sort(times.begin(), times.end());
  r.seconds = times[times.size() / 2];
  return r;
}

/// Side by side: the same window of each image, 3× enlarged (nearest), left to right.
Image crops(const std::vector<const Image*>& images, int x0, int y0, int w, int h) {
  constexpr int z = 3, gap = 4;
  const int n = int(images.size());
  Image out = make_image(n * w * z + (n - 1) * gap, h * z, 3);
  for (int k = 0; k < n; ++k)
    for (int y = 0; y < h * z; ++y)
      for (int x = 0; x < w * z; ++x)
        for (int c = 0; c < 3; ++c)
          out.at(k * (w * z + gap) + x, y, c) =
              images[std::size_t(k)]->at(x0 + x / z, y0 + y / z, c);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dgtex_shading_study SCENE [FIGURE_DIR]\n");
    return 2;
  }
  SceneParse p = load_scene(argv[1]);
  if (!p.ok() || !p.scene.environment) {
    std::fprintf(stderr, "%s\n", p.ok() ? "the scene has no environment" : p.error.c_str());
    return 1;
  }
  p.scene.camera.width = kWidth, p.scene.camera.height = kHeight;
  // Per environment setting, its own reference (the expectation differs between a sampled
  // environment light and `samples` 0's lookups). 0: no Monte Carlo noise at all — what is left
  // is aliasing and filtering, which is what specular anti-aliasing acts on.
  std::printf("scenes/glossy.json %dx%d; references: 1024 spp, specular AA off\n\n", kWidth,
              kHeight);
  std::printf(
      "| environment samples (reference's) | AA 1 spp | plain 1 | plain 4 | plain 9 | "
      "plain 16 | plain 64 | plain 256 | plain spp to reach AA 1 spp |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  Run aa16, plain16, reference16;
  for (const auto& [env, ref_env] : {std::pair{0, 0}, std::pair{1, 1}, std::pair{16, 1}}) {
    const Run reference = render_with(p.scene, false, 1024, ref_env, 1, true);
    const Run aa = render_with(p.scene, true, 1, env);
    std::vector<Run> plain;
    for (const int spp : {1, 4, 9, 16, 64, 256})
      plain.push_back(render_with(p.scene, false, spp, env));
    for (const bool display : {false, true}) {
      const double target = psnr(aa.image, reference.image, display);
      std::printf("| %d (%d)%s | %.2f", env, ref_env, display ? ", display" : "", target);
      int reach = 0;
      const int spps[] = {1, 4, 9, 16, 64, 256};
      for (std::size_t k = 0; k < plain.size(); ++k) {
        const double q = psnr(plain[k].image, reference.image, display);
        if (!reach && q >= target) reach = spps[k];
        std::printf(" | %.2f", q);
      }
      std::printf(" | %s |\n", reach ? ("≤ " + std::to_string(reach)).c_str() : "> 256");
    }
    std::printf("|   mean luminance AA / plain 1 spp / reference | %.4f / %.4f / %.4f |\n",
                mean_luminance(aa.image), mean_luminance(plain[0].image),
                mean_luminance(reference.image));
    if (env == 16) aa16 = aa, plain16 = plain[0], reference16 = reference;
  }
  // Cost: the frame at 1 spp with the scene's own environment samples, median of 7.
  const Run on = render_with(p.scene, true, 1, 1, 7), off = render_with(p.scene, false, 1, 1, 7);
  std::printf("frame time at 1 spp (median of 7): AA %.4f s, none %.4f s: AA costs %.1f %%\n",
              on.seconds, off.seconds, 100 * (on.seconds - off.seconds) / on.seconds);
  if (argc > 2) {
    const std::filesystem::path dir = argv[2];
    std::filesystem::create_directories(dir);
    const auto save = [&](const Image& im, const std::string& name) {
      const std::string e = save_image(im, (dir / name).string());
      if (!e.empty()) std::fprintf(stderr, "%s\n", e.c_str());
    };
    save(crops({&plain16.image, &aa16.image, &reference16.image}, 0, 60, 96, 48),
         "shading-glossy-crops.png");
    save(crops({&plain16.image, &aa16.image, &reference16.image}, 30, 28, 60, 40),
         "shading-torus-crops.png");
  }
  return 0;
}
