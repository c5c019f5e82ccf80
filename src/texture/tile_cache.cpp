// The tile cache (tile_cache.hpp): one map and one least-recently-used list under a mutex. The
// threads' memos answer most lookups without it, and a render's misses are few (each tile is
// read once while it stays resident), so one lock serves (bench/RESULTS.md, "Tiled textures").
#include "dgtex/texture/tile_cache.hpp"

#include <algorithm>
#include <stdexcept>

namespace dgtex {

namespace {

std::uint64_t next_cache_id() {
  static std::atomic<std::uint64_t> next{1};  // 0 marks an empty memo slot
  return next.fetch_add(1);
}

}  // namespace

TileCache::TileCache(std::size_t budget_bytes) : id_(next_cache_id()), budget_(budget_bytes) {
  stats_.budget_bytes = budget_bytes;
}

std::uint32_t TileCache::new_file_id() {
  const std::uint32_t id = next_file_.fetch_add(1);
  if (id >= (1u << 22)) throw std::length_error("TileCache: more than 2^22 files opened");
  return id;
}

TileCacheStats TileCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::shared_ptr<const Tile> TileCache::find(Key key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = map_.find(key);
  if (it == map_.end()) return nullptr;
  ++stats_.hits;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  it->second.tile->referenced.store(false, std::memory_order_relaxed);  // its recency: now
  return it->second.tile;
}

std::shared_ptr<const Tile> TileCache::insert(Key key, std::shared_ptr<const Tile> tile) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.misses;
  // Another thread may have read the same tile meanwhile: keep one copy.
  if (const auto it = map_.find(key); it != map_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second.lru);
    return it->second.tile;
  }
  const std::size_t bytes = tile->bytes();
  // A tile larger than the whole budget is used and not kept: the budget holds whatever else.
  if (bytes > budget_) return tile;
  // Least recently used first; a tile a memo used since (referenced) goes to the front once —
  // at most one round of second chances, however busy the other threads' memos are.
  std::size_t chances = map_.size();
  while (stats_.bytes + bytes > budget_ && !lru_.empty()) {
    const auto victim = map_.find(lru_.back());
    if (chances > 0 && victim->second.tile->referenced.exchange(false, std::memory_order_relaxed)) {
      --chances;
      lru_.splice(lru_.begin(), lru_, victim->second.lru);
      continue;
    }
    stats_.bytes -= victim->second.tile->bytes();
    map_.erase(victim);
    lru_.pop_back();
    ++stats_.evictions;
  }
  lru_.push_front(key);
  map_.emplace(key, Entry{tile, lru_.begin()});
  stats_.bytes += bytes;
  stats_.tiles = map_.size();
  stats_.peak_bytes = std::max(stats_.peak_bytes, stats_.bytes);
  stats_.peak_tiles = std::max(stats_.peak_tiles, stats_.tiles);
  return tile;
}

bool TileCache::contains(Key key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_.count(key) > 0;
}

std::vector<std::string> TileCache::errors() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return errors_;
}

void TileCache::report_error(const std::string& message) {
  has_errors_.store(true, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::find(errors_.begin(), errors_.end(), message) == errors_.end() &&
      errors_.size() < 100)  // a broken file's every tile would say the same
    errors_.push_back(message);
}

}  // namespace dgtex
