#include "render_command.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "dgtex/io/extension.hpp"
#include "dgtex/math/norms.hpp"
#include "dgtex/render/render_scene.hpp"
#include "dgtex/render/scene_json.hpp"

namespace dgtex::cli {

namespace {
/// NaN passes CLI11's Range (every comparison with it is false): refused here first.
const CLI::Validator kFinite(
    [](std::string& text) -> std::string {
      try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && std::isfinite(v)) return {};
      } catch (const std::exception&) {
      }
      return "not a finite number: " + text;
    },
    "FINITE");
/// CLI11's range check for a knob's documented range (KnobRange).
CLI::Range in(KnobRange r) {
  return CLI::Range(r.lo, r.hi);
}
}  // namespace

CLI::App* add_render_command(CLI::App& app, RenderOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a scene (default: the built-in scene) with footprint-filtered textures");
  cmd->add_option("scene", o.scene, "Scene file (JSON, docs/scene-format.md)");
  cmd->add_option("-o,--output", o.output,
                  "Output image: .png, .jpg, .tif or .exr (AOVs need .exr)")
      ->capture_default_str();
  cmd->add_option("--filter", o.filter, "Texture filter for every material")
      ->check(CLI::IsMember(all_names(kFilterNames)));
  cmd->add_option("--footprint", o.footprint,
                  "Footprint model for texture lookups (docs/footprint-accuracy.md)")
      ->check(CLI::IsMember(all_names(render::kFootprintModelNames)));
  cmd->add_option("--norm", o.norm, "Norm that sizes the trilinear LOD (formulas.md §13)")
      ->check(CLI::IsMember(all_names(kNormNames)));
  cmd->add_option("--max-aniso", o.max_aniso, "Largest anisotropy honoured (aniso, ewa)")
      ->check(kFinite)
      ->check(in(kMaxAnisotropyRange));
  cmd->add_option("--lod-bias", o.lod_bias, "Added to every LOD (log2)")
      ->check(kFinite)
      ->check(in(kLodBiasRange));
  cmd->add_option("--ewa-cutoff", o.ewa_cutoff, "EWA's Gaussian truncated at this many sigma")
      ->check(kFinite)
      ->check(in(kEwaCutoffRange));
  cmd->add_option("--ewa-minor-texels", o.ewa_minor_texels,
                  "EWA's level: where the Gaussian's minor sigma spans this many texels")
      ->check(kFinite)
      ->check(in(kEwaMinorTexelsRange));
  cmd->add_flag("--no-specular-aa", o.no_specular_aa,
                "Glossy highlights without specular anti-aliasing (docs/shading.md)");
  cmd->add_option("--texture-cache-mb", o.texture_cache_mb,
                  "Memory for tiled textures' tiles (.tx; read as lookups need them, least "
                  "recently used evicted; default: the scene's render.texture_cache_mb, 1024)")
      ->check(CLI::Range(1, render::kMaxTextureCacheMb));
  cmd->add_option("--max-texture-texels", o.max_texture_texels,
                  "The most texels an image texture or environment read whole may have, its "
                  "levels together; a larger file is an error before it is read (default: the "
                  "scene's render.max_texture_texels, 268435456 = 16384^2)")
      ->check(CLI::Range(1LL, static_cast<long long>(kMaxTextureTexelsLimit)));
  cmd->add_flag("--fast-ewa", o.fast_ewa,
                "EWA's speed settings (FilterOptions::fast_ewa(): cutoff 2, minor texels 0.5, "
                "max anisotropy 8; texture.md)");
  cmd->add_option("--spp", o.spp, "Samples per pixel (stratified)")
      ->check(CLI::Range(1, render::kMaxSpp));
  cmd->add_option("--width", o.width, "Image width (overrides the scene's)")
      ->check(CLI::Range(1, render::kMaxImageSide));
  cmd->add_option("--height", o.height, "Image height (overrides the scene's)")
      ->check(CLI::Range(1, render::kMaxImageSide));
  cmd->add_option("--threads", o.threads, "Worker threads (0: all cores; at most 16 per core)")
      ->check(CLI::Range(0, render::max_threads()));
  cmd->add_option("--aov", o.aovs,
                  "AOVs as EXR channels: uv,jacobian,sigma,lod,normal,depth,curvature")
      ->delimiter(',')
      ->check(CLI::IsMember(all_names(render::kAovNames)));
  cmd->add_option(
         "--crop", o.crop,
         "x0,y0,x1,y1: render only pixels [x0, x1) x [y0, y1): an .exr keeps the full size as its "
         "display window (dgtex merge puts crops together), other formats are cropped")
      ->delimiter(',')
      ->expected(4)
      ->type_name("INT");
  cmd->add_flag("-q,--quiet", o.quiet, "No progress bar");
  cmd->add_flag("--print-scene", o.print_scene, "Print the built-in scene's JSON and exit");
  return cmd;
}

int run_render(const RenderOptions& o) {
  using namespace dgtex::render;
  if (o.print_scene) {
    std::cout << default_scene_json() << '\n';
    return 0;
  }
  if (!o.aovs.empty() && !has_extension(o.output, ".exr")) {
    std::cerr << "dgtex render: --aov needs an .exr output (got " << o.output << ")\n";
    return 2;
  }
  SceneParse parsed = o.scene.empty() ? default_scene() : load_scene(o.scene);
  if (!parsed.ok()) {
    std::cerr << "dgtex render: " << parsed.error << '\n';
    return 1;
  }
  Scene& scene = parsed.scene;
  // Command-line filter settings apply to every material, including those with their own.
  SceneOverrides over;
  over.width = o.width, over.height = o.height, over.spp = o.spp;
  if (o.filter) over.filter = parse_name(kFilterNames, *o.filter);  // checked by CLI11
  if (o.norm) over.norm = parse_name(kNormNames, *o.norm);
  if (o.footprint) over.footprint = parse_name(render::kFootprintModelNames, *o.footprint);
  over.fast_ewa = o.fast_ewa;
  if (o.no_specular_aa) over.specular_aa = false;
  over.texture_cache_mb = o.texture_cache_mb;
  over.max_texture_texels = o.max_texture_texels;
  over.max_anisotropy = o.max_aniso, over.lod_bias = o.lod_bias;
  over.ewa_cutoff = o.ewa_cutoff, over.ewa_minor_texels = o.ewa_minor_texels;
  RenderSettings settings;
  settings.threads = o.threads;
  std::optional<std::array<int, 4>> crop;
  if (!o.crop.empty()) {
    const int w = o.width.value_or(scene.camera.width), h = o.height.value_or(scene.camera.height);
    const std::array<int, 4> c{o.crop[0], o.crop[1], o.crop[2], o.crop[3]};
    if (!window_inside(c, w, h)) {
      std::cerr << "dgtex render: --crop " << c[0] << "," << c[1] << "," << c[2] << "," << c[3]
                << ": expected 0 <= x0 < x1 <= " << w << " and 0 <= y0 < y1 <= " << h
                << " (the image is " << w << "x" << h << ")\n";
      return 2;
    }
    crop = c;
    settings.window = c;
  }
  settings.progress = !o.quiet && isatty(STDERR_FILENO);  // no \r updates into a log file
  for (const std::string& a : o.aovs)
    settings.aovs.push_back(*parse_aov(a));
  const SceneRender rendered = render_scene(scene, over, settings);
  if (!rendered.ok()) {
    std::cerr << "dgtex render: " << rendered.error << '\n';
    return 1;
  }
  for (const std::string& w : rendered.warnings)
    std::cerr << "dgtex render: warning: " << w << '\n';
  if (const TileCacheStats& c = rendered.texture_cache; c.misses > 0 && !o.quiet)
    std::cerr << "dgtex render: texture cache: " << c.misses << " tiles read, peak "
              << (c.peak_bytes >> 20) << " of " << (c.budget_bytes >> 20) << " MiB, " << c.evictions
              << " evicted\n";
  Frame frame = crop ? crop_frame(rendered.frame, *crop) : rendered.frame;
  if (crop && !has_extension(o.output, ".exr")) {  // a plain cropped picture
    frame.color.x_origin = frame.color.y_origin = 0;
    frame.color.full_width = frame.color.full_height = 0;
  }
  if (const std::string e = save_frame(frame, o.output); !e.empty()) {
    std::cerr << "dgtex render: " << e << '\n';
    return 1;
  }
  std::cout << "dgtex render: wrote " << std::filesystem::absolute(o.output).string() << " ("
            << scene.camera.width << "x" << scene.camera.height;
  if (crop)
    std::cout << " cropped to [" << (*crop)[0] << ", " << (*crop)[2] << ") x [" << (*crop)[1]
              << ", " << (*crop)[3] << ")";
  std::cout << ", " << scene.render.spp << " spp, "
            << (o.filter ? *o.filter : std::string("scene filters")) << ", ";
  if (const FilterOptions& f = scene.render.filter; f.filter == Filter::ewa)
    std::cout << "EWA cutoff " << f.ewa_cutoff << " sigma, minor " << f.ewa_minor_texels
              << " texels, max aniso " << f.max_anisotropy << ", ";
  std::cout << frame.seconds << " s)\n";
  return 0;
}

}  // namespace dgtex::cli
