// A tiled file's levels through the tile cache (cached_levels.hpp), and Texture::region: the
// texels a lookup reads, as a view every filter kernel takes — a resident level, one cached
// tile, or a patch gathered from tiles.
#include "cached_levels.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <system_error>

#include "texel_decode.hpp"
#include "texel_kernels.hpp"

namespace dgtex {

namespace texture_detail {

std::shared_ptr<const Tile> CachedLevels::tile(int l, int tx, int ty) const {
  return cache->get(TileCache::key(file_id, l, tx, ty), [&] { return read(l, tx, ty); });
}

std::vector<std::string> CachedLevels::errors() const {
  std::vector<std::string> out;
  if (!failed()) return out;  // the common case: one load, no lock
  for (std::string& e : cache->errors())
    if (e.rfind(error_prefix(), 0) == 0) out.push_back(std::move(e));
  return out;
}

void CachedLevels::fail(const std::string& message) const {
  failed_.store(true, std::memory_order_relaxed);
  cache->report_error(message);
}

std::shared_ptr<const Tile> CachedLevels::read(int l, int tx, int ty) const {
  const Level& lv = levels[std::size_t(l)];
  auto t = std::make_shared<Tile>();
  const int x0 = tx * lv.tile_width, y0 = ty * lv.tile_height;
  t->width = std::min(lv.tile_width, lv.width - x0);
  t->height = std::min(lv.tile_height, lv.height - y0);
  t->stride = lv.tile_width, t->channels = channels;
  t->texels.assign(std::size_t(lv.tile_width) * lv.tile_height * channels + 1, 0.0f);
  const std::string where = error_prefix() + std::to_string(l) + ", tile (" + std::to_string(tx) +
                            ", " + std::to_string(ty) + ") [texels " + std::to_string(x0) + "-" +
                            std::to_string(x0 + t->width - 1) + " x " + std::to_string(y0) + "-" +
                            std::to_string(y0 + t->height - 1) + "]: ";
  const auto zeros = [&](const std::string& why) {
    fail(where + why);
    std::fill(t->texels.begin(), t->texels.end(), 0.0f);
    return t;
  };
  // The file as it was opened: a file rewritten meanwhile would mix two images' tiles.
  std::error_code e1, e2;
  const std::uintmax_t size = std::filesystem::file_size(path, e1);
  const auto time = std::filesystem::last_write_time(path, e2);
  if (e1 || e2 || size != file_size || time != mtime)
    return zeros("the file changed on disk (or went away) since it was opened");
  const OIIO::stride_t xstride = OIIO::stride_t(channels) * sizeof(float);
  const OIIO::stride_t ystride = xstride * lv.tile_width;
  if (!input->read_tiles(0, l, lv.x + x0, lv.x + x0 + t->width, lv.y + y0, lv.y + y0 + t->height, 0,
                         1, 0, channels, OIIO::TypeDesc::FLOAT, t->texels.data(), xstride,
                         ystride)) {
    std::string why = input->geterror();
    std::replace(why.begin(), why.end(), '\n', ' ');
    return zeros("cannot read the tile (" + why + ")");
  }
  for (int y = 0; y < t->height; ++y) {
    float* row = t->texels.data() + std::size_t(y) * lv.tile_width * channels;
    if (srgb) decode_srgb_texels(row, std::size_t(t->width), channels, uint8);
    for (int k = 0; k < t->width * channels; ++k)
      if (!std::isfinite(row[k])) return zeros("non-finite texel values");
  }
  return t;
}

Texture TextureAccess::cached(std::shared_ptr<const CachedLevels> levels, Wrap wrap_u,
                              Wrap wrap_v) {
  Texture t;
  t.wrap_u_ = wrap_u, t.wrap_v_ = wrap_v;
  t.channels_ = levels->channels;
  std::vector<std::pair<int, int>> sizes;
  for (const CachedLevels::Level& l : levels->levels)
    sizes.emplace_back(l.width, l.height);
  t.cached_ = std::move(levels);
  t.stored_levels_ = true;
  t.set_level_sizes(sizes);
  return t;
}

}  // namespace texture_detail

using namespace texture_detail;

namespace {

/// A lookup's gathered patch: a Region's view points into it, or into a tile that the
/// thread's tile memo keeps alive, until the thread's next region() call.
struct RegionScratch {
  std::vector<float> patch;
};
RegionScratch& scratch() {
  thread_local RegionScratch s;
  return s;
}

}  // namespace

Texture::Region Texture::region(int l, int x0, int y0, int x1, int y1) const {
  const int w = level_width(l), h = level_height(l);
  const bool inside = x0 >= 0 && y0 >= 0 && x1 < w && y1 < h;
  if (!cached_) return {view_of(levels_[std::size_t(l)]), inside};
  const CachedLevels& c = *cached_;
  const CachedLevels::Level& lv = c.levels[std::size_t(l)];
  const int tw = lv.tile_width, th = lv.tile_height, channels = channels_;
  RegionScratch& s = scratch();
  if (inside && x0 / tw == x1 / tw && y0 / th == y1 / th) {  // one tile holds the box
    const Tile& t = c.tile_ref(l, x0 / tw, y0 / th);
    return {{t.texels.data(), t.width, t.height, t.stride, channels, t.texels.size(), x0 / tw * tw,
             y0 / th * th},
            true};
  }
  // A patch of exactly the box. Every texel of it is written below (no fill per lookup); the
  // spare float after it, for 4-wide loads, is zero.
  const int pw = x1 - x0 + 1, ph = y1 - y0 + 1;
  const std::size_t floats = std::size_t(pw) * ph * channels;
  if (s.patch.size() < floats + 1) s.patch.resize(floats + 1);
  float* patch = s.patch.data();
  patch[floats] = 0;
  const std::size_t texel_bytes = std::size_t(channels) * sizeof(float);
  if (inside) {
    // Within the level (the common case: a box across a tile edge): each tile it overlaps
    // once, its rows of the box copied whole.
    for (int ty = y0 / th; ty <= y1 / th; ++ty)
      for (int tx = x0 / tw; tx <= x1 / tw; ++tx) {
        const Tile& t = c.tile_ref(l, tx, ty);
        const int ax = std::max(x0, tx * tw), bx = std::min(x1, tx * tw + tw - 1);
        const int ay = std::max(y0, ty * th), by = std::min(y1, ty * th + th - 1);
        for (int y = ay; y <= by; ++y)
          std::memcpy(patch + (std::size_t(y - y0) * pw + std::size_t(ax - x0)) * channels,
                      t.at(ax - tx * tw, y - ty * th), std::size_t(bx - ax + 1) * texel_bytes);
      }
    return {{patch, pw, ph, pw, channels, floats + 1, x0, y0}, true};
  }
  // Across the level's edge: every texel through the wrap modes (black: zeros), copied in runs
  // that stay within one tile and step by one texel.
  for (int y = y0; y <= y1; ++y) {
    float* dst = patch + std::size_t(y - y0) * pw * channels;
    const int yi = wrap_index(y, h, wrap_v_);
    if (yi < 0) {
      std::fill(dst, dst + std::size_t(pw) * channels, 0.0f);
      continue;
    }
    for (int x = x0; x <= x1;) {
      const int xi = wrap_index(x, w, wrap_u_);
      if (xi < 0) {
        std::fill(dst + std::size_t(x - x0) * channels, dst + std::size_t(x - x0 + 1) * channels,
                  0.0f);
        ++x;
        continue;
      }
      const int tx = xi / tw, ty = yi / th;
      int run = 1;
      while (x + run <= x1 && (xi + run) / tw == tx && wrap_index(x + run, w, wrap_u_) == xi + run)
        ++run;
      const Tile& t = c.tile_ref(l, tx, ty);
      std::memcpy(dst + std::size_t(x - x0) * channels, t.at(xi - tx * tw, yi - ty * th),
                  std::size_t(run) * texel_bytes);
      x += run;
    }
  }
  return {{patch, pw, ph, pw, channels, floats + 1, x0, y0}, true};
}

}  // namespace dgtex
