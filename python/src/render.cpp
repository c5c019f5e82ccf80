// render/: the renderer, on a scene file, JSON text or the built-in scene — the same call
// sequence as `dgtex render` (parse, apply_overrides, World::load, render_frame).
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "dgtex/math/enum_names.hpp"
#include "dgtex/render/aov.hpp"
#include "dgtex/render/overrides.hpp"
#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"
#include "dgtex/render/world.hpp"

namespace dgtex::python {

namespace {

template <class E, std::size_t N>
E named(const std::array<NamedValue<E>, N>& table, const std::string& name, const char* what) {
  if (const auto v = parse_name(table, name)) return *v;
  std::string names;
  for (const auto& v : table)
    names += (names.empty() ? "" : ", ") + std::string(v.name);
  throw py::value_error(std::string(what) + ": expected one of " + names + ", got '" + name + "'");
}

/// Channels [first, first + count) of an image as a read-only (H, W, count) view.
py::array channels_view(const std::shared_ptr<const Image>& im, int first, int count) {
  const auto s = py::ssize_t(sizeof(float));
  py::array a(py::dtype::of<float>(), std::vector<py::ssize_t>{im->height, im->width, count},
              std::vector<py::ssize_t>{im->width * im->channels * s, im->channels * s, s},
              im->texels.data() + first, detail::keep_alive(im));
  detail::make_read_only(a);
  return a;
}

template <class T>
std::optional<T> optional_of(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  return o.cast<T>();
}

void check_range(const std::optional<int>& v, int lo, int hi, const char* name) {
  if (v && (*v < lo || *v > hi))
    throw py::value_error(std::string(name) + ": expected " + std::to_string(lo) + " … " +
                          std::to_string(hi) + ", got " + std::to_string(*v));
}

py::tuple render_scene(const std::optional<std::string>& text,
                       const std::optional<std::string>& path, const std::string& base_dir,
                       const py::object& width, const py::object& height, const py::object& spp,
                       const py::object& filter, const py::object& norm, bool fast_ewa,
                       const py::object& max_anisotropy, const py::object& lod_bias,
                       const py::object& ewa_cutoff, const py::object& ewa_minor_texels,
                       const std::vector<std::string>& aov_names, int threads) {
  using namespace dgtex::render;
  render::SceneOverrides o;
  o.width = optional_of<int>(width), o.height = optional_of<int>(height);
  o.spp = optional_of<int>(spp);
  check_range(o.width, 1, 16384, "width");
  check_range(o.height, 1, 16384, "height");
  check_range(o.spp, 1, 65536, "spp");
  if (!filter.is_none()) o.filter = named(kFilterNames, filter.cast<std::string>(), "filter");
  if (!norm.is_none()) o.norm = named(kNormNames, norm.cast<std::string>(), "norm");
  o.fast_ewa = fast_ewa;
  o.max_anisotropy = optional_of<float>(max_anisotropy);
  o.lod_bias = optional_of<float>(lod_bias);
  o.ewa_cutoff = optional_of<float>(ewa_cutoff);
  o.ewa_minor_texels = optional_of<float>(ewa_minor_texels);
  if (o.max_anisotropy && !(*o.max_anisotropy >= 1 && *o.max_anisotropy <= 1024))
    throw py::value_error("max_anisotropy: expected 1 … 1024");
  if (o.lod_bias && !(*o.lod_bias >= -16 && *o.lod_bias <= 16))
    throw py::value_error("lod_bias: expected -16 … 16");
  if (o.ewa_cutoff && !(*o.ewa_cutoff >= 1 && *o.ewa_cutoff <= 3))
    throw py::value_error("ewa_cutoff: expected 1 … 3");
  if (o.ewa_minor_texels && !(*o.ewa_minor_texels >= 0.25f && *o.ewa_minor_texels <= 4))
    throw py::value_error("ewa_minor_texels: expected 0.25 … 4");
  if (threads < 0 || threads > render::max_threads())
    throw py::value_error("threads: expected 0 (all cores) … " +
                          std::to_string(render::max_threads()) + " (16 per core)");
  RenderSettings settings;
  settings.threads = threads;
  for (const std::string& a : aov_names)
    settings.aovs.push_back(named(kAovNames, a, "aovs"));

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
      apply_overrides(parsed.scene, o);
      WorldLoad loaded = World::load(parsed.scene);
      if (!loaded.ok()) {
        error = loaded.error;
      } else {
        warnings = loaded.world->warnings();
        *frame = render_frame(*loaded.world, settings);
      }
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
    aov_arrays[py::str(std::string(name_of(kAovNames, a)))] = channels_view(aovs, first, count);
    first += count;
  }
  return py::make_tuple(channels_view(color, 0, color->channels), aov_arrays);
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("_render", &render_scene, py::arg("text"), py::arg("path"), py::arg("base_dir"),
        py::arg("width"), py::arg("height"), py::arg("spp"), py::arg("filter"), py::arg("norm"),
        py::arg("fast_ewa"), py::arg("max_anisotropy"), py::arg("lod_bias"), py::arg("ewa_cutoff"),
        py::arg("ewa_minor_texels"), py::arg("aovs"), py::arg("threads"),
        "dgtex.render()'s native half");
  m.def(
      "_default_scene_json", [] { return std::string(render::default_scene_json()); },
      "The built-in scene as JSON text");
}

}  // namespace dgtex::python
