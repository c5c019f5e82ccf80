// render/: the renderer, on a scene file, JSON text or the built-in scene: parsed, then
// render::render_scene(), the very call `dgtex render` makes.
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "dgtex/math/enum_names.hpp"
#include "dgtex/render/aov.hpp"
#include "dgtex/render/render_scene.hpp"
#include "dgtex/render/scene_json.hpp"

namespace dgtex::python {

namespace {

template <class T>
std::optional<T> optional_of(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  return o.cast<T>();
}

py::tuple render_scene(const std::optional<std::string>& text,
                       const std::optional<std::string>& path, const std::string& base_dir,
                       const py::object& width, const py::object& height, const py::object& spp,
                       const py::object& filter, const py::object& norm,
                       const py::object& footprint, bool fast_ewa, const py::object& max_anisotropy,
                       const py::object& lod_bias, const py::object& ewa_cutoff,
                       const py::object& ewa_minor_texels,
                       const std::vector<std::string>& aov_names, int threads,
                       const py::object& specular_aa, const py::object& texture_cache_mb,
                       const py::object& max_texture_texels) {
  using namespace dgtex::render;
  render::SceneOverrides o;
  o.width = optional_of<int>(width), o.height = optional_of<int>(height);
  o.spp = optional_of<int>(spp);
  for (const auto& [value, name] : {std::pair{o.width, "width"}, {o.height, "height"}})
    if (value) in_range(*value, {1, double(kMaxImageSide)}, name);
  if (o.spp) in_range(*o.spp, {1, double(kMaxSpp)}, "spp");
  if (!filter.is_none())
    o.filter = parse_choice(kFilterNames, filter.cast<std::string>(), "filter");
  if (!norm.is_none()) o.norm = parse_choice(kNormNames, norm.cast<std::string>(), "norm");
  if (!footprint.is_none())
    o.footprint = parse_choice(kFootprintModelNames, footprint.cast<std::string>(), "footprint");
  o.fast_ewa = fast_ewa;
  o.specular_aa = optional_of<bool>(specular_aa);
  o.texture_cache_mb = optional_of<int>(texture_cache_mb);
  if (o.texture_cache_mb)
    in_range(*o.texture_cache_mb, {1, double(kMaxTextureCacheMb)}, "texture_cache_mb");
  o.max_texture_texels = optional_of<long long>(max_texture_texels);
  if (o.max_texture_texels)
    in_range(double(*o.max_texture_texels), {1, double(kMaxTextureTexelsLimit)},
             "max_texture_texels");
  o.max_anisotropy = optional_of<float>(max_anisotropy);
  o.lod_bias = optional_of<float>(lod_bias);
  o.ewa_cutoff = optional_of<float>(ewa_cutoff);
  o.ewa_minor_texels = optional_of<float>(ewa_minor_texels);
  if (o.max_anisotropy) in_range(*o.max_anisotropy, kMaxAnisotropyRange, "max_anisotropy");
  if (o.lod_bias) in_range(*o.lod_bias, kLodBiasRange, "lod_bias");
  if (o.ewa_cutoff) in_range(*o.ewa_cutoff, kEwaCutoffRange, "ewa_cutoff");
  if (o.ewa_minor_texels) in_range(*o.ewa_minor_texels, kEwaMinorTexelsRange, "ewa_minor_texels");
  if (threads < 0 || threads > render::max_threads())
    throw py::value_error("threads: expected 0 (all cores) … " +
                          std::to_string(render::max_threads()) + " (16 per core)");
  RenderSettings settings;
  settings.threads = threads;
  for (const std::string& a : aov_names)
    settings.aovs.push_back(parse_choice(kAovNames, a, "aovs"));

  std::vector<std::string> warnings;
  std::string error;
  auto frame = std::make_shared<Frame>();
  {
    py::gil_scoped_release unlocked;
    SceneParse parsed = path   ? load_scene(*path)
                        : text ? parse_scene(*text, "<scene>", base_dir)
                               : default_scene();
    if (!parsed.ok()) {
      error = parsed.error;
    } else {
      SceneRender rendered = render_scene(parsed.scene, o, settings);
      error = std::move(rendered.error);
      warnings = std::move(rendered.warnings);
      *frame = std::move(rendered.frame);
    }
  }
  if (!error.empty()) throw py::value_error(error);
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& w : warnings)
    warn("dgtex.render: " + w);

  const std::shared_ptr<const Image> color(frame, &frame->color);
  const std::shared_ptr<const Image> aovs(frame, &frame->aovs);
  py::dict aov_arrays;
  int first = 0;
  for (Aov a : settings.aovs) {
    const int count = int(aov_channels(a).size());
    aov_arrays[py::str(std::string(name_of(kAovNames, a)))] = image_view(aovs, first, count);
    first += count;
  }
  return py::make_tuple(image_view(color, 0, color->channels), aov_arrays);
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("_render", &render_scene, py::arg("text"), py::arg("path"), py::arg("base_dir"),
        py::arg("width"), py::arg("height"), py::arg("spp"), py::arg("filter"), py::arg("norm"),
        py::arg("footprint"), py::arg("fast_ewa"), py::arg("max_anisotropy"), py::arg("lod_bias"),
        py::arg("ewa_cutoff"), py::arg("ewa_minor_texels"), py::arg("aovs"), py::arg("threads"),
        py::arg("specular_aa"), py::arg("texture_cache_mb"), py::arg("max_texture_texels"),
        "dgtex.render()'s native half");
  m.def(
      "_default_scene_json", [] { return std::string(render::default_scene_json()); },
      "The built-in scene as JSON text");
}

}  // namespace dgtex::python
