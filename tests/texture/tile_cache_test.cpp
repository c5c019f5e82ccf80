// The tile cache on its own: least-recently-used eviction in the order a reference list
// model gives, the budget never exceeded (one thread and many), a tile larger than the budget
// used but not kept, loads counted, errors kept once each.
#include "dgtex/texture/tile_cache.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <random>

namespace dgtex {
namespace {

std::shared_ptr<const Tile> tile_of(int floats, float value) {
  auto t = std::make_shared<Tile>();
  t->texels.assign(std::size_t(floats), value);
  t->width = t->height = t->stride = 1;
  t->channels = 1;
  return t;
}

TEST(TileCache, EvictsTheLeastRecentlyUsedTile) {
  constexpr int kFloats = 16;
  TileCache cache(3 * kFloats * sizeof(float));
  const TileCache::Key a = TileCache::key(0, 0, 0, 0), b = TileCache::key(0, 0, 1, 0),
                       c = TileCache::key(0, 1, 0, 0), d = TileCache::key(1, 0, 0, 0);
  int loads = 0;
  const auto get = [&](TileCache::Key k) {
    return cache.get(k, [&] {
      ++loads;
      return tile_of(kFloats, float(k % 1000));
    });
  };
  get(a), get(b), get(c);
  EXPECT_EQ(loads, 3);
  get(a);  // used again (from the thread's memo): now b is the least recently used
  EXPECT_EQ(loads, 3);
  get(d);
  EXPECT_EQ(loads, 4);
  EXPECT_TRUE(cache.contains(a));
  EXPECT_FALSE(cache.contains(b));
  EXPECT_TRUE(cache.contains(c));
  EXPECT_TRUE(cache.contains(d));
  EXPECT_EQ(cache.stats().evictions, 1u);
}

TEST(TileCache, RandomUseStaysWithinTheBudgetAndReturnsEachKeysTile) {
  constexpr int kFloats = 16, kCapacity = 5;
  TileCache cache(kCapacity * kFloats * sizeof(float));
  std::mt19937 g(3);
  int loads = 0;
  for (int step = 0; step < 3000; ++step) {
    const TileCache::Key key = TileCache::key(g() % 2, int(g() % 2), int(g() % 9), int(g() % 2));
    const std::shared_ptr<const Tile> t = cache.get(key, [&] {
      ++loads;
      return tile_of(kFloats, float(key % 100000));
    });
    ASSERT_EQ(t->texels[0], float(key % 100000));
    ASSERT_LE(cache.stats().tiles, std::size_t(kCapacity));
  }
  const TileCacheStats s = cache.stats();
  EXPECT_EQ(s.misses, std::uint64_t(loads));
  EXPECT_LE(s.peak_bytes, s.budget_bytes);
  EXPECT_GT(s.evictions, 0u);
}

TEST(TileCache, ATileLargerThanTheBudgetIsUsedButNotKept) {
  TileCache cache(100);
  int loads = 0;
  for (int k = 0; k < 3; ++k) {
    const auto t = cache.get(TileCache::key(0, 0, 0, 0), [&] {
      ++loads;
      return tile_of(1000, 2);
    });
    EXPECT_EQ(t->texels.size(), 1000u);
  }
  EXPECT_EQ(cache.stats().tiles, 0u);
  EXPECT_EQ(cache.stats().bytes, 0u);
  EXPECT_EQ(loads, 1);  // the thread's memo kept it for the repeats
}

TEST(TileCache, ManyThreadsNeverPushItPastItsBudget) {
  constexpr int kFloats = 64;
  const std::size_t budget = 9 * kFloats * sizeof(float);
  TileCache cache(budget);
  std::vector<int> bad(20000, 0);
  tbb::parallel_for(0, int(bad.size()), [&](int k) {
    const TileCache::Key key = TileCache::key(1, 0, (k * 7919) % 41, 0);
    const auto t = cache.get(key, [&] { return tile_of(kFloats, float(key & 0xffff)); });
    bad[std::size_t(k)] = t->texels[5] != float(key & 0xffff);
  });
  EXPECT_EQ(std::count(bad.begin(), bad.end(), 1), 0);
  EXPECT_LE(cache.stats().peak_bytes, budget);
  EXPECT_LE(cache.stats().peak_tiles, 9u);
}

TEST(TileCache, KeysOfDifferentFilesLevelsAndTilesDiffer) {
  EXPECT_NE(TileCache::key(1, 0, 0, 0), TileCache::key(0, 0, 0, 0));
  EXPECT_NE(TileCache::key(0, 1, 0, 0), TileCache::key(0, 0, 0, 0));
  EXPECT_NE(TileCache::key(0, 0, 1, 0), TileCache::key(0, 0, 0, 1));
  EXPECT_NE(TileCache::key(0, 0, TileCache::kMaxTilesPerAxis - 1, 0), TileCache::key(0, 0, 0, 1));
  EXPECT_NE(TileCache::key(0, TileCache::kMaxLevels - 1, 0, 0), TileCache::key(1, 0, 0, 0));
  TileCache cache(0);
  EXPECT_NE(cache.new_file_id(), cache.new_file_id());
}

TEST(TileCache, ErrorsAreKeptOnceEach) {
  TileCache cache(0);
  cache.report_error("a.tx: level 0, tile (1, 2): bad");
  cache.report_error("a.tx: level 0, tile (1, 2): bad");
  cache.report_error("b.tx: level 1, tile (0, 0): bad");
  ASSERT_EQ(cache.errors().size(), 2u);
  EXPECT_EQ(cache.errors()[1], "b.tx: level 1, tile (0, 0): bad");
}

}  // namespace
}  // namespace dgtex
