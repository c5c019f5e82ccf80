// Private to the texture module: a tiled file's MIP levels read a tile at a time through a
// TileCache (texture_file.cpp opens them; Texture::region reads them), and the UDIM set.
#pragma once

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/texture_file.hpp"
#include "dgtex/texture/tile_cache.hpp"

namespace dgtex::texture_detail {

struct CachedLevels {
  struct Level {
    int width = 0, height = 0;            ///< texels
    int x = 0, y = 0;                     ///< the data window's origin (read_tiles' coordinates)
    int tile_width = 0, tile_height = 0;  ///< texels
  };
  std::string path;
  std::shared_ptr<TileCache> cache;
  std::uint32_t file_id = 0;
  std::unique_ptr<OIIO::ImageInput> input;  ///< read_tiles with explicit levels: thread-safe
  int channels = 0;                         ///< read: the file's first ≤ 4
  bool srgb = false, uint8 = false;         ///< the decode (texel_decode.hpp)
  std::vector<Level> levels;
  /// The file as opened: a tile read checks that it has not changed since.
  std::uintmax_t file_size = 0;
  std::filesystem::file_time_type mtime;

  /// The tile (tx, ty) of level l, from the cache or the file; a tile that cannot be read is
  /// zeros, and its error (file, level, tile, reason) goes to the cache's errors.
  std::shared_ptr<const Tile> tile(int l, int tx, int ty) const;
  /// The same, alive until this thread's next tile() or tile_ref() (TileCache::get_ref).
  const Tile& tile_ref(int l, int tx, int ty) const {
    return cache->get_ref(TileCache::key(file_id, l, tx, ty), [&] { return read(l, tx, ty); });
  }
  /// The cache's errors about this file.
  std::vector<std::string> errors() const;
  /// Whether any tile read failed (one atomic load: for callers that check every lookup).
  bool failed() const { return failed_.load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<const Tile> read(int l, int tx, int ty) const;
  void fail(const std::string& message) const;
  /// The start of this file's tile errors ("path: level ").
  std::string error_prefix() const { return path + ": level "; }
  mutable std::atomic<bool> failed_{false};
};

/// A UDIM set: tile 1001 + ⌊u⌋ + 10⌊v⌋ covers [⌊u⌋, ⌊u⌋ + 1) × [⌊v⌋, ⌊v⌋ + 1) (v up,
/// conventions.hpp); each tile is a texture of its own, clamped at its edges.
struct UdimTiles {
  std::string pattern;  ///< the path with <UDIM>
  std::map<int, Texture> tiles;
  std::shared_ptr<TileCache> cache;  ///< the tiles' cache (null: every tile is resident)
  Eigen::Array4f missing_color = Eigen::Array4f::Zero();
  /// Lookups that met a missing tile: one warning per tile number.
  void warn_missing(int number) const;
  std::vector<std::string> warnings() const;

 private:
  mutable std::mutex mutex_;
  mutable std::set<int> warned_;
  mutable std::vector<std::string> warnings_;
};

/// load_texture() for one file, and for a UDIM pattern.
TextureLoad load_texture_file(const std::string& path, const TextureFileOptions& options);
TextureLoad load_udim(const std::string& pattern, const TextureFileOptions& options);

/// Makes the textures of the two kinds (Texture's friend).
struct TextureAccess {
  static Texture cached(std::shared_ptr<const CachedLevels> levels, Wrap wrap_u, Wrap wrap_v);
  static Texture udim(std::shared_ptr<const UdimTiles> tiles);
  static const CachedLevels* cached_levels(const Texture& t) { return t.cached_.get(); }
  static const UdimTiles* udim_tiles(const Texture& t) { return t.udim_.get(); }
};

}  // namespace dgtex::texture_detail
