// What a caller changes in a loaded scene before rendering it: image size, samples, and the
// texture filter's knobs for every material. The CLI's `dgtex render` flags and the Python
// package's dgtex.render() keyword arguments are both this one struct, applied by one function,
// so a render asked for either way is the same render.
#pragma once

#include <optional>

#include "dgtex/render/scene.hpp"
#include "dgtex/texture/filter_options.hpp"

namespace dgtex::render {

struct SceneOverrides {
  std::optional<int> width, height, spp;
  std::optional<FootprintModel> footprint;
  std::optional<bool> specular_aa;
  std::optional<int> texture_cache_mb;
  std::optional<long long> max_texture_texels;
  std::optional<Filter> filter;
  std::optional<Norm> norm;
  bool fast_ewa = false;  ///< FilterOptions::fast_ewa()'s knobs; the ones below override them
  std::optional<float> max_anisotropy, lod_bias, ewa_cutoff, ewa_minor_texels;
};

/// Applies `o` to the scene's camera and render settings and to every material's own filter
/// (a material with its own filter gets the overrides too). fast_ewa changes EWA filters only.
void apply_overrides(Scene& scene, const SceneOverrides& o);

}  // namespace dgtex::render
