// A thread-safe cache of texture tiles under a memory budget: the tiles of tiled, MIP-mapped
// files (maketx's .tx, tiled TIFF and EXR) are read when a lookup first touches them and
// evicted least recently used, so that a render's textures can total far more than its memory
// (texture_file.hpp opens such files; docs/texture.md, "Tiled files and the tile cache").
//
// Memory: the cache holds at most budget_bytes() of tiles (decoded to float, as the filters
// read them). Beyond that, each thread keeps the last kMemoTiles tiles it used (so that most
// lookups take no lock; the tile a lookup reads is one of them) — a tile evicted meanwhile
// lives until the thread's memo lets go of it. The fixed overhead is therefore at most
// kMemoTiles × threads × the largest tile.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dgtex {

/// One tile's texels, decoded to linear float: width × height valid texels (a tile at a
/// level's right or bottom edge is cut to the level) at `stride` texels per row, channels
/// interleaved; the buffer has a spare float at the end so that a 4-wide load of the last
/// texel of a 3-channel tile stays inside it.
struct Tile {
  std::vector<float> texels;
  int width = 0, height = 0, stride = 0, channels = 0;
  /// Used since the cache last looked (set by the threads' memo hits, which take no lock):
  /// such a tile gets a second chance before eviction, so that recency stays least recently
  /// *used*, not least recently loaded.
  mutable std::atomic<bool> referenced{false};
  std::size_t bytes() const { return texels.size() * sizeof(float); }
  const float* at(int x, int y) const {
    return texels.data() + (std::size_t(y) * std::size_t(stride) + std::size_t(x)) * channels;
  }
};

struct TileCacheStats {
  std::size_t budget_bytes = 0;
  std::size_t bytes = 0, peak_bytes = 0;  ///< held by the cache (not the threads' memos)
  std::size_t tiles = 0, peak_tiles = 0;
  std::uint64_t hits = 0;       ///< found in the shared map (the memos' hits are not counted)
  std::uint64_t misses = 0;     ///< read from a file
  std::uint64_t evictions = 0;  ///< dropped to stay within the budget
};

class TileCache {
 public:
  /// Tiles each thread keeps besides the cache (see the file comment).
  static constexpr int kMemoTiles = 16;

  explicit TileCache(std::size_t budget_bytes);
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;

  std::size_t budget_bytes() const { return budget_; }
  TileCacheStats stats() const;

  /// A tile's key: the file (new_file_id()), its level and tile column and row.
  using Key = std::uint64_t;
  static constexpr int kMaxLevels = 64;
  static constexpr int kMaxTilesPerAxis = 1 << 18;
  static Key key(std::uint32_t file, int level, int tile_x, int tile_y) {
    return (Key(file) << 42) | (Key(level) << 36) | (Key(tile_y) << 18) | Key(tile_x);
  }
  /// A key space for one file, unique for the cache's lifetime (fewer than 2²² files).
  std::uint32_t new_file_id();

  /// The tile `key`: from the calling thread's memo, the shared map, or `load()` (a function
  /// returning std::shared_ptr<const Tile>, never null; called without the cache's lock, so
  /// that other threads' lookups go on while a tile is read).
  template <class Load>
  std::shared_ptr<const Tile> get(Key key, Load&& load) {
    get_ref(key, std::forward<Load>(load));
    return memo().entries[slot_of(key)].tile;
  }
  /// The same, without a reference count: the tile stays alive (in the thread's memo) until
  /// the thread's next get() or get_ref() — the lookups' hot path, which reads one tile at a
  /// time.
  template <class Load>
  const Tile& get_ref(Key key, Load&& load) {
    MemoEntry& slot = memo().entries[slot_of(key)];
    if (slot.cache == id_ && slot.key == key && slot.tile) {
      if (!slot.tile->referenced.load(std::memory_order_relaxed))
        slot.tile->referenced.store(true, std::memory_order_relaxed);
      return *slot.tile;
    }
    std::shared_ptr<const Tile> t = find(key);
    if (!t) t = insert(key, load());
    slot = {id_, key, std::move(t)};
    return *slot.tile;
  }

  /// Whether the cache holds `key` (its recency untouched): for tests and tools.
  bool contains(Key key) const;

  /// Errors of tile reads (file, tile and reason), each once, in the order they happened;
  /// the lookups that met them read zeros.
  std::vector<std::string> errors() const;
  void report_error(const std::string& message);
  /// Whether errors() says anything (one atomic load).
  bool has_errors() const { return has_errors_.load(std::memory_order_relaxed); }

 private:
  struct MemoEntry {
    std::uint64_t cache = 0;
    Key key = 0;
    std::shared_ptr<const Tile> tile;
  };
  struct Memo {
    MemoEntry entries[kMemoTiles];
  };
  static std::size_t slot_of(Key key) { return std::size_t(key * 0x9E3779B97F4A7C15u >> 60); }
  static Memo& memo() {
    thread_local Memo m;
    return m;
  }
  std::shared_ptr<const Tile> find(Key key);
  std::shared_ptr<const Tile> insert(Key key, std::shared_ptr<const Tile> tile);

  struct Entry {
    std::shared_ptr<const Tile> tile;
    std::list<Key>::iterator lru;
  };
  const std::uint64_t id_;  ///< unique per cache in the process, for the threads' memos
  const std::size_t budget_;
  mutable std::mutex mutex_;
  std::list<Key> lru_;  ///< most recently used first
  std::unordered_map<Key, Entry> map_;
  TileCacheStats stats_;
  std::atomic<std::uint32_t> next_file_{0};
  std::atomic<bool> has_errors_{false};
  std::vector<std::string> errors_;
};

}  // namespace dgtex
