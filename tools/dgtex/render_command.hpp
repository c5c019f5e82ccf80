// `dgtex render [scene.json] -o image.{png,exr}`: renders a scene file, or the built-in default
// scene, with the texture filter and norm chosen on the command line or in the scene.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dgtex::cli {

struct RenderOptions {
  std::string scene;  ///< empty: the built-in scene
  std::string output = "dgtex-render.png";
  std::optional<std::string> filter, norm, footprint;
  std::optional<float> max_aniso, lod_bias, ewa_cutoff, ewa_minor_texels;
  bool no_specular_aa = false;          ///< glossy highlights without the footprint's widening
  std::optional<int> texture_cache_mb;  ///< the tile cache's budget for tiled textures
  std::optional<long long> max_texture_texels;  ///< the budget of a texture read whole
  bool fast_ewa = false;  ///< FilterOptions::fast_ewa()'s knobs (the flags above override them)
  std::optional<int> spp, width, height;
  int threads = 0;
  std::vector<std::string> aovs;
  std::vector<int> crop;  ///< x0, y0, x1, y1 (pixels, x1 and y1 exclusive); empty: the whole image
  bool quiet = false;
  bool print_scene = false;
};

CLI::App* add_render_command(CLI::App& app, RenderOptions& options);
int run_render(const RenderOptions& options);

}  // namespace dgtex::cli
