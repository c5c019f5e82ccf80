// Textures from files, as production renderers keep them:
// - an untiled image without MIP levels is read whole and its pyramid built (Texture(Image));
// - a MIP-mapped file (maketx's .tx, a tiled or MIP-mapped TIFF or EXR) gives its levels as
//   stored, never rebuilt: read whole into memory, or — tiled, with a TileCache — a tile at a
//   time as lookups touch them, under the cache's memory budget;
// - a UDIM set, `name.<UDIM>.tx`: tile 1001 + ⌊u⌋ + 10⌊v⌋ holds [⌊u⌋, ⌊u⌋+1) × [⌊v⌋, ⌊v⌋+1)
//   (v up), each tile a texture of its own whose footprint filters clamp at the tile's edges;
//   a lookup in a tile that has no file gets `missing_color`, and one warning per tile.
// Errors name the file (and for a UDIM set's mismatch, both files; for a bad tile, the level
// and tile). docs/texture.md, "Tiled files, the tile cache and UDIMs".
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "dgtex/texture/image.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/tile_cache.hpp"

namespace dgtex {

struct TextureFileOptions {
  Transfer transfer = Transfer::automatic;
  Wrap wrap_u = Wrap::repeat, wrap_v = Wrap::repeat;  ///< not for UDIM tiles (clamped)
  /// Where tiled files' tiles live; null: tiled files are read whole, their levels as stored.
  std::shared_ptr<TileCache> cache;
  /// A UDIM lookup outside every tile's file (channels beyond the set's: unused).
  Eigen::Array4f missing_color = Eigen::Array4f::Zero();
  /// The most texels a file read whole may have, all its levels together (image.hpp's
  /// kMaxTextureTexels); tiled files read through `cache` are read a tile at a time instead.
  std::size_t max_texels = kMaxTextureTexels;
};

struct TextureLoad {
  Texture texture;
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
};

/// Whether `path` names a UDIM set (it holds the token <UDIM>).
bool is_udim_path(const std::string& path);

/// The most tiles a UDIM set may have (numbers 1001–9999 exist; sets this large do not).
inline constexpr int kMaxUdimTiles = 1000;

/// Opens `path` as the file comment says. A MIP-mapped file read whole is budgeted as
/// load_image() budgets an image (all levels together, kMaxImageValues and max_texels).
TextureLoad load_texture(const std::string& path, const TextureFileOptions& options = {});

/// What a texture's lookups met and could not read (a cached file's bad tiles: file, level,
/// tile and reason; the lookups read zeros there), and what they warned of (a UDIM set's
/// missing tiles, once each). Empty for resident textures.
std::vector<std::string> texture_errors(const Texture& texture);
std::vector<std::string> texture_warnings(const Texture& texture);
/// Whether texture_errors() would say anything (cheap enough to ask after every lookup).
bool texture_failed(const Texture& texture);

}  // namespace dgtex
