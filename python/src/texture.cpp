// texture/: images through OpenImageIO, and footprint-filtered lookups (§1.10–1.12).
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

#include "bindings.hpp"
#include "dgtex/math/enum_names.hpp"
#include "dgtex/texture/filter_options.hpp"
#include "dgtex/texture/image.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/texture_file.hpp"
#include "footprint.hpp"

namespace dgtex::python {

namespace {

/// (H, W) or (H, W, C ≤ 4) numbers as an Image (row 0 at the top), checked finite.
Image image_from_array(py::handle obj, const char* name) {
  const py::array probe = py::array::ensure(obj);
  if (!probe || (probe.ndim() != 2 && probe.ndim() != 3))
    throw py::value_error(std::string(name) + ": expected an image array (H, W) or (H, W, C)");
  const py::ssize_t h = probe.shape(0), w = probe.shape(1);
  const py::ssize_t c = probe.ndim() == 3 ? probe.shape(2) : 1;
  if (c < 1 || c > 4) throw py::value_error(std::string(name) + ": expected 1 to 4 channels");
  if (h < 1 || w < 1 || h > 1 << 16 || w > 1 << 16)
    throw py::value_error(std::string(name) + ": expected 1 … 65536 texels a side");
  const Array<float> a =
      probe.ndim() == 3 ? input<float>(obj, name, {w, c}, h) : input<float>(obj, name, {w}, h);
  Image im = make_image(int(w), int(h), int(c));
  std::copy(a.data(), a.data() + a.size(), im.texels.begin());
  for (float t : im.texels)
    if (!std::isfinite(t)) throw py::value_error(std::string(name) + ": non-finite texel values");
  return im;
}

Transfer transfer_of(const py::object& srgb) {
  if (srgb.is_none()) return Transfer::automatic;
  return srgb.cast<bool>() ? Transfer::srgb : Transfer::linear;
}

struct PyTexture {
  std::shared_ptr<const Texture> texture;
  std::string source;
};

FilterOptions options(const std::string& filter, const std::string& norm, float max_anisotropy,
                      float lod_bias, float ewa_sigma, float ewa_cutoff, float ewa_minor_texels) {
  FilterOptions o;
  o.filter = parse_choice(kFilterNames, filter, "filter");
  o.norm = parse_choice(kNormNames, norm, "norm");
  in_range(max_anisotropy, kMaxAnisotropyRange, "max_anisotropy");
  in_range(lod_bias, kLodBiasRange, "lod_bias");
  in_range(ewa_sigma, kEwaSigmaRange, "ewa_sigma");
  in_range(ewa_cutoff, kEwaCutoffRange, "ewa_cutoff");
  in_range(ewa_minor_texels, kEwaMinorTexelsRange, "ewa_minor_texels");
  o.max_anisotropy = max_anisotropy, o.lod_bias = lod_bias, o.ewa_sigma = ewa_sigma;
  o.ewa_cutoff = ewa_cutoff, o.ewa_minor_texels = ewa_minor_texels;
  return o;
}

/// Writes lookups[0, count) for rows [first, first + count) of uv (N, 2) and J (N, 2, 2),
/// straight from the arrays' memory (a row of J with anything not finite: non_finite_input).
void pack(const float* uv, const float* j, std::size_t first, std::size_t count,
          TextureLookup* lookups) {
  uv += 2 * first, j += 4 * first;
  for (std::size_t k = 0; k < count; ++k, uv += 2, j += 4)
    lookups[k] = {Vec2<float>(uv[0], uv[1]), jacobian_from_row(j)};
}

/// uv and J checked: J an (N, 2, 2) array (`array` set) or a batch (`batch` filled).
struct LookupInput {
  Array<float> uv, array;
  std::vector<TextureJacobian<float>> batch;
  std::size_t size() const { return std::size_t(uv.shape(0)); }
};
LookupInput lookup_input(py::handle uv_obj, py::handle j_obj) {
  LookupInput in;
  in.uv = input<float>(uv_obj, "uv", {2});
  std::size_t nj;
  if (py::isinstance<Jacobians>(j_obj) || py::isinstance<Footprints>(j_obj)) {
    in.batch = jacobians_of<float>(j_obj);
    nj = in.batch.size();
  } else {
    in.array = input<float>(j_obj, "J", {2, 2});
    nj = std::size_t(in.array.shape(0));
  }
  if (nj != in.size())
    throw py::value_error("J: " + std::to_string(nj) + " Jacobians for " +
                          std::to_string(in.size()) + " (u, v)");
  return in;
}

/// The lookups, all built (the C++ caller's form, for the timing baseline).
std::vector<TextureLookup> all_lookups(const LookupInput& in) {
  std::vector<TextureLookup> lookups(in.size());
  if (in.batch.empty() && in.size())
    pack(in.uv.data(), in.array.data(), 0, in.size(), lookups.data());
  for (std::size_t k = 0; k < in.batch.size(); ++k)
    lookups[k] = {Vec2<float>(in.uv.data()[2 * k], in.uv.data()[2 * k + 1]), in.batch[k]};
  return lookups;
}

/// Texture::sample() over all of `in` into out: an array J is packed a chunk at a time (so the
/// lookups stay in cache between packing and sampling rather than going out to memory and
/// back), a batch's all at once.
void sample_into(const Texture& t, const LookupInput& in, const FilterOptions& o,
                 TextureSample* out) {
  if (!in.batch.empty() || !in.size()) {
    const std::vector<TextureLookup> lookups = all_lookups(in);
    t.sample(std::span<const TextureLookup>(lookups), std::span(out, lookups.size()), o);
    return;
  }
  constexpr std::size_t kChunk = 2048;  // 56 KiB of lookups: within L2
  TextureLookup chunk[kChunk];
  for (std::size_t first = 0; first < in.size(); first += kChunk) {
    const std::size_t count = std::min(kChunk, in.size() - first);
    pack(in.uv.data(), in.array.data(), first, count, chunk);
    t.sample(std::span<const TextureLookup>(chunk, count), std::span(out + first, count), o);
  }
}

py::object sample(const PyTexture& t, py::handle uv_obj, py::handle j_obj, const FilterOptions& o,
                  bool details) {
  const LookupInput in = lookup_input(uv_obj, j_obj);
  auto out = std::make_shared<std::vector<TextureSample>>(in.size());
  {
    py::gil_scoped_release unlocked;
    sample_into(*t.texture, in, o, out->data());
  }
  const py::array values = field_view(
      out, [](const TextureSample& s) -> const auto& { return s.value; });
  py::object first = values[py::make_tuple(py::slice(py::none(), py::none(), py::none()),
                                           py::slice(0, t.texture->channels(), 1))];
  if (!details) return first;
  return py::make_tuple(first,
                        field_view(
                            out, [](const TextureSample& s) -> const auto& { return s.lod; }),
                        status_codes(*out, [](const TextureSample& s) { return s.status; }));
}

/// Best seconds of the C++ batched Texture::sample() on lookups already built, the output
/// allocated per call (bench/python/bench_bindings.py's baseline).
double time_sample(const PyTexture& t, py::handle uv_obj, py::handle j_obj, const FilterOptions& o,
                   int repeats) {
  const std::vector<TextureLookup> lookups = all_lookups(lookup_input(uv_obj, j_obj));
  py::gil_scoped_release unlocked;
  double best = 1e300;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<TextureSample> out(lookups.size());
    t.texture->sample(std::span<const TextureLookup>(lookups), std::span(out), o);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

void bind_texture(py::module_& m) {
  py::class_<PyTexture>(m, "Texture",
                        "A filtered texture: an image's MIP pyramid and summed-area table, "
                        "sampled over each lookup's footprint. (u, v) has v up: v = 1 is the "
                        "image's top row.")
      .def(py::init([](py::object source, const std::string& wrap, py::object srgb,
                       py::object cache_mb) {
             const Wrap w = parse_choice(kWrapNames, wrap, "wrap");
             PyTexture t;
             if (py::isinstance<py::str>(source) ||
                 py::isinstance(source, py::module_::import("os").attr("PathLike"))) {
               t.source = py::str(py::module_::import("os").attr("fspath")(source));
               TextureFileOptions o;
               o.transfer = transfer_of(srgb);
               o.wrap_u = o.wrap_v = w;
               if (!cache_mb.is_none()) {
                 const int mb = cache_mb.cast<int>();
                 in_range(mb, {1, double(1 << 20)}, "cache_mb");
                 o.cache = std::make_shared<TileCache>(std::size_t(mb) << 20);
               }
               TextureLoad l = load_texture(t.source, o);
               if (!l.ok()) throw py::value_error(l.error);
               t.texture = std::make_shared<const Texture>(std::move(l.texture));
             } else {
               Image im = image_from_array(source, "image");
               if (transfer_of(srgb) == Transfer::srgb) decode_srgb(im);
               t.source = "<array>";
               t.texture = std::make_shared<const Texture>(std::move(im), w);
             }
             return t;
           }),
           py::arg("image"), py::arg("wrap") = "repeat", py::arg("srgb") = py::none(),
           py::arg("cache_mb") = py::none(),
           "image: a path (PNG, JPEG, EXR, TIFF, HDR through OpenImageIO; a MIP-mapped .tx "
           "keeps its levels as stored; a path with <UDIM> is a UDIM set) or an (H, W) / (H, W, "
           "C) array (row 0 at the top, C ≤ 4). srgb: None decodes 8/16-bit and sRGB-tagged "
           "files (arrays are linear); True decodes from sRGB; False takes values as linear. "
           "cache_mb: tiled files are read a tile at a time through a tile cache of this many "
           "MiB (None: read whole).")
      .def_property_readonly("width", [](const PyTexture& t) { return t.texture->level_width(0); })
      .def_property_readonly("height",
                             [](const PyTexture& t) { return t.texture->level_height(0); })
      .def_property_readonly(
          "storage",
          [](const PyTexture& t) {
            switch (t.texture->storage()) {
              case Texture::Storage::cached:
                return "cached";
              case Texture::Storage::udim:
                return "udim";
              default:
                return "resident";
            }
          },
          "'resident' (in memory), 'cached' (tiles read through the tile cache) or 'udim'")
      .def(
          "errors", [](const PyTexture& t) { return texture_errors(*t.texture); },
          "Tiles the lookups could not read (file, level, tile, reason), each once")
      .def(
          "warnings", [](const PyTexture& t) { return texture_warnings(*t.texture); },
          "UDIM tiles without a file that lookups met, each once")
      .def_property_readonly("channels", [](const PyTexture& t) { return t.texture->channels(); })
      .def_property_readonly(
          "levels", [](const PyTexture& t) { return t.texture->levels(); },
          "MIP levels, the base included")
      .def_property_readonly(
          "wrap",
          [](const PyTexture& t) { return std::string(name_of(kWrapNames, t.texture->wrap())); })
      .def(
          "level",
          [](const PyTexture& t, int l) {
            if (l < 0 || l >= t.texture->levels())
              throw py::value_error("level: expected 0 … " +
                                    std::to_string(t.texture->levels() - 1));
            if (t.texture->storage() != Texture::Storage::resident)
              throw py::value_error("level: the texture's levels are not in memory (" +
                                    std::string(t.texture->storage() == Texture::Storage::udim
                                                    ? "a UDIM set"
                                                    : "a tile cache") +
                                    ")");
            // The texture is immutable and shared: the view keeps it alive.
            std::shared_ptr<const Image> im(t.texture, &t.texture->level(l));
            return image_view(im, 0, im->channels);
          },
          py::arg("l"), "MIP level l as a read-only (H, W, C) float32 array (linear)")
      .def(
          "sample",
          [](const PyTexture& t, py::handle uv, py::handle j, const std::string& filter,
             const std::string& norm, float max_anisotropy, float lod_bias, float ewa_sigma,
             float ewa_cutoff, float ewa_minor_texels, bool details) {
            return sample(t, uv, j,
                          options(filter, norm, max_anisotropy, lod_bias, ewa_sigma, ewa_cutoff,
                                  ewa_minor_texels),
                          details);
          },
          py::arg("uv"), py::arg("J"), py::arg("filter") = "ewa", py::arg("norm") = "sigma1",
          py::arg("max_anisotropy") = FilterOptions{}.max_anisotropy,
          py::arg("lod_bias") = FilterOptions{}.lod_bias,
          py::arg("ewa_sigma") = FilterOptions{}.ewa_sigma,
          py::arg("ewa_cutoff") = FilterOptions{}.ewa_cutoff,
          py::arg("ewa_minor_texels") = FilterOptions{}.ewa_minor_texels,
          py::arg("details") = false,
          "Filtered lookups at uv (N, 2) over the footprints J (an (N, 2, 2) array, or a "
          "Jacobians or Footprints batch) → (N, channels) float32, linear. filter: 'nearest', "
          "'bilinear', 'trilinear', 'aniso', 'sat', 'ewa' (the CLI's names and knobs). A lookup "
          "with non-finite uv is zero (status non_finite_input); with an invalid J, bilinear "
          "at level 0 (status no_derivatives), never a silent zero footprint. details=True "
          "returns (values, lod (N,), status (N,) uint8).")
      .def(
          "_time_sample",
          [](const PyTexture& t, py::handle uv, py::handle j, const std::string& filter,
             int repeats) {
            FilterOptions o;
            o.filter = parse_choice(kFilterNames, filter, "filter");
            return time_sample(t, uv, j, o, repeats);
          },
          py::arg("uv"), py::arg("J"), py::arg("filter"), py::arg("repeats"))
      .def("__repr__", [](const PyTexture& t) {
        return "<dgtex.Texture " + t.source + " " + std::to_string(t.texture->level_width(0)) +
               "x" + std::to_string(t.texture->level_height(0)) + "x" +
               std::to_string(t.texture->channels()) + ">";
      });

  m.def(
      "load_image",
      [](py::object path, const std::string& transfer, bool data,
         bool channel_names) -> py::object {
        const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
        const Transfer t = parse_choice(kTransferNames, transfer, "transfer");
        ImageLoad l;
        {
          py::gil_scoped_release unlocked;
          l = load_image(p, t, data ? ImageUse::data : ImageUse::texture);
        }
        if (!l.ok()) throw py::value_error(l.error);
        const std::vector<std::string> names = l.image.channel_names;
        const auto image = std::make_shared<const Image>(std::move(l.image));
        py::array a = image_view(image, 0, image->channels);
        if (channel_names) return py::make_tuple(a, names);
        return a;
      },
      py::arg("path"), py::arg("transfer") = "auto", py::arg("data") = false,
      py::arg("channel_names") = false,
      "An image file as a read-only (H, W, C) float32 array, linear (transfer 'auto' decodes "
      "8/16-bit and sRGB-tagged files; 'srgb' always; 'linear' never). As a texture (the "
      "default): at most 4 channels, NaN/Inf refused; data=True: every channel, NaN/Inf kept "
      "(a render's AOV EXR, NaN where there is none). channel_names=True returns (array, "
      "names): EXR files keep their channels in name order after R, G, B, A.");
  m.def(
      "save_image",
      [](py::object path, py::handle array, const std::string& transfer) {
        const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
        const Image im = image_from_array(array, "image");
        const Transfer t = parse_choice(kTransferNames, transfer, "transfer");
        std::string e;
        {
          py::gil_scoped_release unlocked;
          e = save_image(im, p, t);
        }
        if (!e.empty()) throw py::value_error(e);
      },
      py::arg("path"), py::arg("image"), py::arg("transfer") = "auto",
      "Writes a linear (H, W, C) image atomically: EXR/HDR as float, other formats as 8-bit "
      "sRGB (transfer 'linear': 8-bit without encoding)");
}

}  // namespace dgtex::python
