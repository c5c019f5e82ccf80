// The footprint study (docs/footprint-accuracy.md): every footprint model × filter on scenes seen
// directly, in curved mirrors and through glass, against the true pixel integral.
//
// The truth is the same renderer with footprint-free lookups only: at 8× the resolution, every
// texture read bilinearly at level 0 (no J is used anywhere on the path), 64 jittered stratified
// samples per fine pixel — 4096 per image pixel, through the exact mirror and glass chain. The
// box-pixel truth averages each 8×8 block; the Gaussian-pixel truth weights the fine pixels by a
// Gaussian of σ = 1/√12 image pixels (truncated at 3σ). Its precision is the PSNR of the same
// truth made with 1024 samples a pixel against it (S vs 2S samples a side), printed per scene.
// Scores are over the pixels that matter for the scene: those of the specular object (away
// from its silhouette) for mirror and glass scenes, every textured pixel otherwise.
//
// Usage: dgtex_footprint_study [FIGURE_DIR]
// Prints the markdown tables; FIGURE_DIR gets, per mirror and glass scene, the Gaussian truth
// and |render − truth| × 4 for EWA under each footprint model (differentials, anisotropic
// cone, cone, camera), left to right.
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

constexpr int kFine = 8;      // truth resolution factor
constexpr int kFineSpp = 64;  // samples per fine pixel: 4096 per image pixel

struct StudyScene {
  std::string name, json;
  std::string object;  ///< the specular object's material name ("" for direct scenes)
};

const char* kWall = R"("textures": {"grid": {"type": "checker", "squares": 16}},)";

std::string mirror_scene(const std::string& object) {
  return std::string(R"({
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 30,
             "width": 160, "height": 120},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  )") + kWall +
         R"(
  "materials": {"chrome": {"type": "mirror", "color": [1, 1, 1]},
                "wall": {"texture": "grid", "uv_scale": [0.15, 0.15]}},
  "objects": [)" +
         object + R"(,
    {"type": "plane", "material": "wall", "transform": {"translate": [0, 0, 9]}}]
})";
}

std::vector<StudyScene> scenes() {
  std::vector<StudyScene> s;
  s.push_back({"plane", R"({
  "camera": {"eye": [0, 1, 0], "target": [0, 0.8, 4], "up": [0, 1, 0], "fov_y": 40,
             "width": 160, "height": 90},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  "textures": {"checker": {"type": "checker", "squares": 8, "colors": [[1, 1, 1], [0, 0, 0]]}},
  "materials": {"floor": {"texture": "checker", "uv_scale": [0.5, 0.5], "color": [1, 1, 1]}},
  "objects": [{"type": "plane", "material": "floor", "transform": {"rotate": [1, 0, 0, -90]}}]
})",
               ""});
  s.push_back({"mirror-sphere",
               mirror_scene(R"({"type": "sphere", "material": "chrome", "radius": 1})"), "chrome"});
  s.push_back({"mirror-cylinder", mirror_scene(R"({"type": "cylinder", "material": "chrome",
     "radius": 0.7, "height": 3, "transform": {"rotate": [1, 0, 0, -90]}})"),
               "chrome"});
  s.push_back({"mirror-torus", mirror_scene(R"({"type": "torus", "material": "chrome",
     "radius": 1.1, "minor_radius": 0.45, "transform": {"rotate": [1, 0, 0, -60]}})"),
               "chrome"});
  const std::string glass_head = std::string(R"({
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 30,
             "width": 160, "height": 120},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  )") + kWall + R"(
  "materials": {"glass": {"type": "glass", "ior": 1.5, "color": [1, 1, 1]},
                "wall": {"texture": "grid", "uv_scale": [0.15, 0.15]}},
  "objects": [)";
  const std::string glass_tail = R"(,
    {"type": "plane", "material": "wall", "transform": {"translate": [0, 0, -3]}}]
})";
  s.push_back({"glass-sphere",
               glass_head + R"({"type": "sphere", "material": "glass", "radius": 1})" + glass_tail,
               "glass"});
  // A thick slab: two bounded planes 0.5 apart, outward normals, turned 35° about y.
  s.push_back({"glass-slab",
               glass_head + R"(
    {"type": "plane", "material": "glass", "size": [2.2, 2.2],
     "transform": {"rotate": [0, 1, 0, 35], "translate": [0.1434, 0, 0.2048]}},
    {"type": "plane", "material": "glass", "size": [2.2, 2.2],
     "transform": {"rotate": [0, 1, 0, 215], "translate": [-0.1434, 0, -0.2048]}})" +
                   glass_tail,
               "glass"});
  s.push_back({"torus-uv", R"({
  "camera": {"eye": [0, 2.2, 3.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40,
             "width": 160, "height": 120},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  "textures": {"grid": {"type": "checker", "squares": 16}},
  "materials": {"t": {"texture": "grid", "uv_scale": [8, 2]}},
  "objects": [{"type": "torus", "material": "t", "radius": 1, "minor_radius": 0.4,
               "transform": {"rotate": [1, 0, 0, -90]}}]
})",
               ""});
  const std::string earth = "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthSpherical.jpg";
  if (std::filesystem::exists(earth))
    s.push_back({"earth-sphere",
                 R"({
  "camera": {"eye": [0, 0, 3.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40,
             "width": 160, "height": 120},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  "textures": {"earth": {"type": "image", "path": ")" +
                     earth + R"("}},
  "materials": {"e": {"texture": "earth", "mapping": "spherical"}},
  "objects": [{"type": "sphere", "material": "e", "radius": 1,
               "transform": {"rotate": [1, 0, 0, -75]}}]
})",
                 ""});
  else
    std::fprintf(stderr, "earth-sphere left out: %s is missing (assimp-testmodels)\n",
                 earth.c_str());
  return s;
}

Scene parse(const StudyScene& s) {
  SceneParse p = parse_scene(s.json, s.name + ".json");
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.error.c_str());
    std::exit(1);
  }
  return p.scene;
}

Frame render_scene_once(const Scene& scene) {
  const WorldLoad w = World::load(scene);
  if (!w.ok()) {
    std::fprintf(stderr, "%s\n", w.error.c_str());
    std::exit(1);
  }
  RenderSettings settings;
  settings.threads = 2;
  return render_frame(*w.world, settings);
}

struct Truth {
  Image box, gaussian;
};

/// The fine render reduced to image pixels: 8×8 block means, and the Gaussian pixel.
Truth reduce(const Image& fine, int w, int h) {
  Truth t{make_image(w, h, 3), make_image(w, h, 3)};
  const double sigma = kFine / std::sqrt(12.0);
  const int reach = int(std::ceil(3 * sigma));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double box[3] = {0, 0, 0}, g[3] = {0, 0, 0}, total = 0;
      for (int fy = 0; fy < kFine; ++fy)
        for (int fx = 0; fx < kFine; ++fx)
          for (int c = 0; c < 3; ++c)
            box[c] += fine.at(x * kFine + fx, y * kFine + fy, c);
      const double cx = (x + 0.5) * kFine, cy = (y + 0.5) * kFine;
      for (int fy = int(cy) - reach; fy <= int(cy) + reach; ++fy)
        for (int fx = int(cx) - reach; fx <= int(cx) + reach; ++fx) {
          if (fx < 0 || fy < 0 || fx >= fine.width || fy >= fine.height) continue;
          const double dx = fx + 0.5 - cx, dy = fy + 0.5 - cy,
                       q = (dx * dx + dy * dy) / (sigma * sigma);
          if (q >= 9) continue;
          const double wgt = std::exp(-0.5 * q);
          total += wgt;
          for (int c = 0; c < 3; ++c)
            g[c] += wgt * fine.at(fx, fy, c);
        }
      for (int c = 0; c < 3; ++c) {
        t.box.at(x, y, c) = float(box[c] / (kFine * kFine));
        t.gaussian.at(x, y, c) = float(g[c] / total);
      }
    }
  return t;
}

/// The scene at kFine× the resolution, every lookup bilinear at level 0.
Image truth_render(Scene scene, int fine_spp) {
  scene.camera.width *= kFine, scene.camera.height *= kFine;
  scene.render.spp = fine_spp;
  scene.render.filter.filter = Filter::bilinear;  // no footprint anywhere; jittered strata
  for (MaterialDesc& m : scene.materials)
    m.filter.reset();
  return render_scene_once(scene).color;
}

/// The pixels scored: the specular object's (its centre hits it, and so do its 8 neighbours'),
/// or every pixel whose box truth is not the plain background.
std::vector<int> mask(const StudyScene& s, const Scene& scene, const Image& box) {
  const int w = scene.camera.width, h = scene.camera.height;
  std::vector<char> on(std::size_t(w) * h, 0);
  if (!s.object.empty()) {
    Scene flat = scene;  // the object painted an unlit red
    for (MaterialDesc& m : flat.materials)
      if (m.name == s.object) {
        m = MaterialDesc{};
        m.name = s.object;
        m.color = Color(1, 0, 0);
      }
    flat.render.ambient = Color(1, 1, 1);
    flat.lights.clear();
    const Image id = render_scene_once(flat).color;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        on[std::size_t(y) * w + x] = id.at(x, y, 0) == 1 && id.at(x, y, 1) == 0;
  } else {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        bool background = true;
        for (int c = 0; c < 3; ++c)
          background = background && box.at(x, y, c) == float(scene.render.background(c));
        on[std::size_t(y) * w + x] = !background;
      }
  }
  std::vector<int> pixels;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          all = all && on[std::size_t(y + dy) * w + x + dx];
      if (all) pixels.push_back(y * w + x);
    }
  return pixels;
}

double psnr(const Image& a, const Image& b, const std::vector<int>& pixels) {
  double se = 0;
  for (const int p : pixels)
    for (int c = 0; c < 3; ++c) {
      const double d = double(a.texels[std::size_t(p) * 3 + c]) - b.texels[std::size_t(p) * 3 + c];
      se += d * d;
    }
  return 10 * std::log10(3.0 * double(pixels.size()) / se);
}

struct Cell {
  std::string model, filter;
  double box, gaussian, ns;
  Image image;
};

void save_errors(const std::string& dir, const std::string& name, const Image& truth,
                 const std::vector<const Cell*>& cells) {
  const int w = truth.width, h = truth.height, gap = 4;
  Frame f;
  f.color = make_image(int(cells.size() + 1) * (w + gap) - gap, h, 3);
  std::fill(f.color.texels.begin(), f.color.texels.end(), 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        f.color.at(x, y, c) = truth.at(x, y, c);
        for (std::size_t k = 0; k < cells.size(); ++k)
          f.color.at(int(k + 1) * (w + gap) + x, y, c) =
              std::min(1.0f, 4 * std::abs(cells[k]->image.at(x, y, c) - truth.at(x, y, c)));
      }
  const std::string path = dir + "/footprint-study-" + name + ".png";
  if (const std::string e = save_frame(f, path); !e.empty())
    std::fprintf(stderr, "%s\n", e.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string figures = argc > 1 ? argv[1] : "";
  const std::vector<std::pair<const char*, FootprintModel>> models = {
      {"differentials", FootprintModel::differentials},
      {"aniso-cone", FootprintModel::aniso_cone},
      {"cone", FootprintModel::cone},
      {"camera", FootprintModel::camera}};
  const std::vector<std::pair<const char*, Filter>> filters = {
      {"ewa", Filter::ewa}, {"aniso", Filter::anisotropic}, {"trilinear", Filter::trilinear}};
  const std::vector<std::pair<const char*, Filter>> kConvergence = {
      {"bilinear", Filter::bilinear},
      {"trilinear", Filter::trilinear},
      {"aniso", Filter::anisotropic},
      {"ewa", Filter::ewa}};
  std::vector<std::vector<double>> convergence;  // [scene][filter × spp]
  std::vector<std::string> names, precision;
  std::vector<std::vector<Cell>> table;  // [scene][row]
  for (const StudyScene& s : scenes()) {
    std::fprintf(stderr, "%s ...\n", s.name.c_str());
    const Scene scene = parse(s);
    const int w = scene.camera.width, h = scene.camera.height;
    const Truth truth = reduce(truth_render(scene, kFineSpp), w, h);
    const Truth half = reduce(truth_render(scene, kFineSpp / 4), w, h);
    const std::vector<int> pixels = mask(s, scene, truth.box);
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %zu | %.1f | %.1f |", s.name.c_str(), pixels.size(),
                  psnr(half.box, truth.box, pixels), psnr(half.gaussian, truth.gaussian, pixels));
    precision.push_back(line);
    names.push_back(s.name);
    std::vector<Cell>& cells = table.emplace_back();
    const auto run = [&](const char* model, FootprintModel m, const char* fname, Filter f) {
      Scene sc = scene;
      sc.render.footprint = m;
      sc.render.filter.filter = f;
      const Frame frame = render_scene_once(sc);
      cells.push_back({model, fname, psnr(frame.color, truth.box, pixels),
                       psnr(frame.color, truth.gaussian, pixels), frame.seconds * 1e9 / (w * h),
                       frame.color});
    };
    run("—", FootprintModel::differentials, "bilinear", Filter::bilinear);
    for (const auto& [mname, m] : models)
      for (const auto& [fname, f] : filters)
        run(mname, m, fname, f);
    // Supersampling: each filter at 1, 4 and 16 spp (and bilinear at 64) against the box truth.
    std::vector<double>& conv = convergence.emplace_back();
    for (const auto& [fname, f] : kConvergence)
      for (const int spp : {1, 4, 16, 64}) {
        if (spp == 64 && f != Filter::bilinear) continue;
        Scene sc = scene;
        sc.render.filter.filter = f;
        sc.render.spp = spp;
        conv.push_back(psnr(render_scene_once(sc).color, truth.box, pixels));
      }
    if (!figures.empty() && !s.object.empty()) {
      std::vector<const Cell*> ewa;
      for (const Cell& c : cells)
        if (c.filter == "ewa") ewa.push_back(&c);
      save_errors(figures, s.name, truth.gaussian, ewa);
    }
  }
  // One row per model and filter, one column per scene: PSNR against the box truth / the
  // Gaussian truth; then the same rows' time per pixel.
  const auto header = [&](const char* first) {
    std::printf("| %s |", first);
    for (const std::string& n : names)
      std::printf(" %s |", n.c_str());
    std::printf("\n|---|");
    for (std::size_t k = 0; k < names.size(); ++k)
      std::printf("---:|");
    std::printf("\n");
  };
  // One row per model and filter, each cell as `cell` writes it.
  const auto model_table = [&](const char* title, auto&& cell) {
    std::printf("%s\n\n", title);
    header("model, filter");
    for (std::size_t r = 0; r < table[0].size(); ++r) {
      std::printf("| %s, %s |", table[0][r].model.c_str(), table[0][r].filter.c_str());
      for (const std::vector<Cell>& cells : table)
        cell(cells[r]);
      std::printf("\n");
    }
  };
  model_table("PSNR (dB) against the box-pixel truth / the Gaussian-pixel truth:",
              [](const Cell& c) { std::printf(" %.1f / %.1f |", c.box, c.gaussian); });
  model_table("\nTime per pixel (ns, the whole 1-spp frame on 2 threads):",
              [](const Cell& c) { std::printf(" %.0f |", c.ns); });
  std::printf(
      "\nSupersampling (differentials): PSNR (dB) against the box truth at 1, 4, 16 spp:\n\n");
  header("filter, spp");
  {
    std::size_t r = 0;
    for (const auto& [fname, f] : kConvergence)
      for (const int spp : {1, 4, 16, 64}) {
        if (spp == 64 && f != Filter::bilinear) continue;
        std::printf("| %s, %d |", fname, spp);
        for (const std::vector<double>& c : convergence)
          std::printf(" %.1f |", c[r]);
        std::printf("\n");
        ++r;
      }
  }
  std::printf("\nThe truths' precision (the truth at 1024 samples a pixel against 4096):\n\n");
  std::printf(
      "| scene | pixels scored | box truth (dB) | Gaussian truth (dB) |\n|---|---:|---:|---:|\n");
  for (const std::string& p : precision)
    std::printf("%s\n", p.c_str());
  return 0;
}
