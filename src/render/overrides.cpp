#include "dgtex/render/overrides.hpp"

namespace dgtex::render {

namespace {

void apply(FilterOptions& f, const SceneOverrides& o) {
  if (o.filter) f.filter = *o.filter;
  if (o.norm) f.norm = *o.norm;
  if (o.fast_ewa && f.filter == Filter::ewa) {  // (its anisotropy bound: EWA's only)
    const FilterOptions fast = FilterOptions::fast_ewa();
    f.ewa_cutoff = fast.ewa_cutoff;
    f.ewa_minor_texels = fast.ewa_minor_texels;
    f.max_anisotropy = fast.max_anisotropy;
  }
  if (o.max_anisotropy) f.max_anisotropy = *o.max_anisotropy;
  if (o.lod_bias) f.lod_bias = *o.lod_bias;
  if (o.ewa_cutoff) f.ewa_cutoff = *o.ewa_cutoff;
  if (o.ewa_minor_texels) f.ewa_minor_texels = *o.ewa_minor_texels;
}

}  // namespace

void apply_overrides(Scene& scene, const SceneOverrides& o) {
  if (o.width) scene.camera.width = *o.width;
  if (o.height) scene.camera.height = *o.height;
  if (o.spp) scene.render.spp = *o.spp;
  if (o.footprint) scene.render.footprint = *o.footprint;
  if (o.specular_aa) scene.render.specular_aa = *o.specular_aa;
  if (o.texture_cache_mb) scene.render.texture_cache_mb = *o.texture_cache_mb;
  if (o.max_texture_texels) scene.render.max_texture_texels = *o.max_texture_texels;
  apply(scene.render.filter, o);
  for (MaterialDesc& m : scene.materials)
    if (m.filter) apply(*m.filter, o);
}

}  // namespace dgtex::render
