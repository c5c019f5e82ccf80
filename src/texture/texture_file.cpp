// Opening texture files (texture_file.hpp): untiled images, MIP levels as stored, tiled files
// through a tile cache. UDIM sets are in udim.cpp.
#include "dgtex/texture/texture_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "cached_levels.hpp"
#include "exr_header.hpp"
#include "texel_decode.hpp"

namespace dgtex {

using namespace texture_detail;

namespace {

/// The largest tile a cached file may have: 2²⁴ floats (64 MiB), far above maketx's 64².
constexpr std::size_t kMaxTileValues = std::size_t(1) << 24;

std::string level_name(int m) {
  return "level " + std::to_string(m);
}

}  // namespace

namespace texture_detail {

/// One file (not a UDIM pattern): see load_texture().
TextureLoad load_texture_file(const std::string& path, const TextureFileOptions& o) {
  TextureLoad out;
  if (const std::string e = exr_header_problem(path); !e.empty()) {
    out.error = path + ": " + e;
    return out;
  }
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string why = OIIO::geterror();
    std::replace(why.begin(), why.end(), '\n', ' ');
    out.error = path + ": cannot open (" + why + ")";
    return out;
  }
  std::vector<OIIO::ImageSpec> specs;
  for (int m = 0; m < TileCache::kMaxLevels; ++m) {
    OIIO::ImageSpec s;
    if (!in->seek_subimage(0, m, s)) break;
    specs.push_back(s);
  }
  (void)OIIO::geterror();  // seeking past the last level leaves a message: not an error
  if (specs.empty()) {
    out.error = path + ": cannot read its header";
    return out;
  }
  const OIIO::ImageSpec& s0 = specs[0];
  const bool tiled = s0.tile_width > 0 && s0.tile_height > 0;
  if (specs.size() == 1 && !(tiled && o.cache)) {  // one untiled level: read whole, as ever
    in.reset();
    ImageLoad img = load_image(path, o.transfer, ImageUse::texture, o.max_texels);
    if (!img.ok()) {
      out.error = img.error;
      return out;
    }
    out.texture = Texture(std::move(img.image), o.wrap_u, o.wrap_v);
    return out;
  }
  // The levels' headers, checked before anything is allocated.
  const int channels = std::min(s0.nchannels, 4);
  for (std::size_t m = 0; m < specs.size(); ++m) {
    const OIIO::ImageSpec& s = specs[m];
    const std::string where = path + ": " + level_name(int(m)) + ": ";
    if (s.width <= 0 || s.height <= 0 || s.nchannels < 1 || s.depth > 1) {
      out.error = where + "empty, or not a 2-D image";
      return out;
    }
    if (s.nchannels != s0.nchannels) {
      out.error = where + std::to_string(s.nchannels) + " channels where level 0 has " +
                  std::to_string(s0.nchannels);
      return out;
    }
    if (m > 0 && (s.width > specs[m - 1].width || s.height > specs[m - 1].height)) {
      out.error = where + std::to_string(s.width) + "x" + std::to_string(s.height) +
                  " is larger than the level before";
      return out;
    }
  }
  const bool srgb = decodes_srgb(s0, o.transfer);
  const bool uint8 = s0.format.basetype == OIIO::TypeDesc::UINT8;
  if (tiled && o.cache) {
    auto c = std::make_shared<CachedLevels>();
    for (std::size_t m = 0; m < specs.size(); ++m) {
      const OIIO::ImageSpec& s = specs[m];
      const std::string where = path + ": " + level_name(int(m)) + ": ";
      if (s.tile_width <= 0 || s.tile_height <= 0 || s.tile_depth > 1 ||
          std::size_t(s.tile_width) * std::size_t(s.tile_height) * channels > kMaxTileValues) {
        out.error = where + "tiles of " + std::to_string(s.tile_width) + "x" +
                    std::to_string(s.tile_height) + " texels are not usable (at most " +
                    std::to_string(kMaxTileValues >> 20) + " Mi values a tile)";
        return out;
      }
      if ((s.width + s.tile_width - 1) / s.tile_width > TileCache::kMaxTilesPerAxis ||
          (s.height + s.tile_height - 1) / s.tile_height > TileCache::kMaxTilesPerAxis) {
        out.error = where + "more than " + std::to_string(TileCache::kMaxTilesPerAxis) +
                    " tiles along an axis";
        return out;
      }
      c->levels.push_back({s.width, s.height, s.x, s.y, s.tile_width, s.tile_height});
    }
    std::error_code e1, e2;
    c->file_size = std::filesystem::file_size(path, e1);
    c->mtime = std::filesystem::last_write_time(path, e2);
    if (e1 || e2) {
      out.error = path + ": cannot stat (" + (e1 ? e1 : e2).message() + ")";
      return out;
    }
    c->path = path;
    c->cache = o.cache;
    c->file_id = o.cache->new_file_id();
    c->input = std::move(in);
    c->channels = channels, c->srgb = srgb, c->uint8 = uint8;
    out.texture = TextureAccess::cached(std::move(c), o.wrap_u, o.wrap_v);
    return out;
  }
  // Every level read whole, budgeted together as one image is.
  double values = 0, texels = 0;
  for (const OIIO::ImageSpec& s : specs) {
    values += double(s.width) * double(s.height) * channels;
    texels += double(s.width) * double(s.height);
  }
  if (texels > double(o.max_texels)) {
    out.error = path + ": its " + std::to_string(specs.size()) + " levels of " +
                std::to_string(s0.width) + "x" + std::to_string(s0.height) + " are" +
                over_texel_budget(o.max_texels);
    return out;
  }
  if (values > double(kMaxImageValues)) {
    out.error = path + ": its " + std::to_string(specs.size()) + " levels of " +
                std::to_string(s0.width) + "x" + std::to_string(s0.height) + "x" +
                std::to_string(s0.nchannels) + " are over the " +
                std::to_string(kMaxImageValues >> 20) + " Mi-value budget of an image";
    return out;
  }
  std::vector<Image> levels;
  for (std::size_t m = 0; m < specs.size(); ++m) {
    Image im = make_image(specs[m].width, specs[m].height, channels);
    if (!in->read_image(0, int(m), 0, channels, OIIO::TypeDesc::FLOAT, im.texels.data())) {
      std::string why = in->geterror();
      std::replace(why.begin(), why.end(), '\n', ' ');
      out.error = path + ": " + level_name(int(m)) + ": cannot read pixels (" + why + ")";
      return out;
    }
    if (srgb)
      decode_srgb_texels(im.texels.data(), std::size_t(im.width) * im.height, channels, uint8);
    for (const float t : im.texels)
      if (!std::isfinite(t)) {
        out.error = path + ": " + level_name(int(m)) + ": non-finite texel values";
        return out;
      }
    levels.push_back(std::move(im));
  }
  out.texture = Texture::from_levels(std::move(levels), o.wrap_u, o.wrap_v);
  return out;
}

}  // namespace texture_detail

TextureLoad load_texture(const std::string& path, const TextureFileOptions& options) {
  if (is_udim_path(path)) return load_udim(path, options);
  return load_texture_file(path, options);
}

std::vector<std::string> texture_errors(const Texture& t) {
  if (const CachedLevels* c = TextureAccess::cached_levels(t)) return c->errors();
  std::vector<std::string> out;
  if (const UdimTiles* u = TextureAccess::udim_tiles(t))
    for (const auto& [number, tile] : u->tiles)
      for (std::string& e : texture_errors(tile))
        out.push_back(std::move(e));
  return out;
}

bool texture_failed(const Texture& t) {
  if (const CachedLevels* c = TextureAccess::cached_levels(t)) return c->failed();
  // A UDIM set: its tiles share one cache, which says in one load whether any read failed.
  if (const UdimTiles* u = TextureAccess::udim_tiles(t); u && u->cache && u->cache->has_errors())
    for (const auto& [number, tile] : u->tiles)
      if (texture_failed(tile)) return true;
  return false;
}

std::vector<std::string> texture_warnings(const Texture& t) {
  if (const UdimTiles* u = TextureAccess::udim_tiles(t)) return u->warnings();
  return {};
}

}  // namespace dgtex
