// Textures from files (texture_file.hpp) against independent values: tiled MIP-mapped files
// made here by OpenImageIO's make_texture (maketx's library call) give, through the tile cache,
// the very lookups of the same stored levels held in memory, under any budget and from many
// threads, with the cache never holding more than its budget; level 0 is the untiled image's;
// UDIM sets pick tiles by (u, v), clamp at tile edges, and warn once of a missing tile; and
// bad files (truncated, corrupt, changed on disk, mixed channel counts, non-finite texels)
// give errors naming the file and the tile, never a NaN.
#include "dgtex/texture/texture_file.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <cstring>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "support/texture_files.hpp"
#include "texture/jacobians.hpp"

namespace dgtex {
namespace {

namespace fs = std::filesystem;

constexpr Filter kAll[] = {Filter::nearest,     Filter::bilinear, Filter::trilinear,
                           Filter::anisotropic, Filter::sat,      Filter::ewa};
constexpr Wrap kWraps[] = {Wrap::repeat, Wrap::clamp, Wrap::mirror, Wrap::black};

fs::path scratch() {
  return test::scratch_dir("dgtex-texfile");
}

/// A smooth pattern with texel noise, so that every level and tile differs.
Image pattern(int w, int h, int c, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> noise(0, 0.25f);
  Image im = make_image(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < c; ++ch)
        im.at(x, y, ch) =
            0.5f + 0.3f * std::sin(0.07f * x * (ch + 1) + 0.05f * y) + noise(g) - 0.125f;
  return im;
}

using test::write_texture;

struct Lookup {
  Vec2<float> uv;
  TextureJacobian<float> j;
};

/// Lookups everywhere, outside [0, 1]² too, from magnified to far minified and anisotropic.
std::vector<Lookup> lookups(int n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> at(-0.6f, 1.6f), entry(-1, 1), scale(-11, -2);
  std::vector<Lookup> out;
  for (int k = 0; k < n; ++k) {
    const float s = std::exp2(scale(g));
    out.push_back(
        {{at(g), at(g)},
         test::jacobian(s * entry(g), s * entry(g) * 0.2f, s * entry(g) * 0.2f, s * entry(g))});
  }
  return out;
}

TextureLoad load(const fs::path& p, Wrap wrap, std::shared_ptr<TileCache> cache = nullptr) {
  TextureFileOptions o;
  o.wrap_u = o.wrap_v = wrap;
  o.cache = std::move(cache);
  return load_texture(p.string(), o);
}

/// Each lookup's value, equal bit for bit — but for EWA (and sat, which is EWA on a cached
/// texture) across a level's edge: a resident level wraps texel by texel in one running sum,
/// a cached one sums its gathered patch in the even/odd sums of the interior, so those differ
/// by float rounding of a sum of up to a few hundred texels (≤ 1e-5 here); elsewhere they too are
/// equal.
void expect_same_lookups(const Texture& cached, const Texture& resident,
                         const std::vector<Lookup>& ls) {
  for (const Filter f : kAll) {
    int equal = 0;
    for (const Lookup& l : ls) {
      FilterOptions o;
      o.filter = f;
      const TextureSample a = cached.sample(l.uv, l.j, o);
      if (f == Filter::sat) o.filter = Filter::ewa;
      const TextureSample b = resident.sample(l.uv, l.j, o);
      const bool same = (a.value == b.value).all();
      equal += same;
      if (o.filter == Filter::ewa)
        ASSERT_LE((a.value - b.value).abs().maxCoeff(), 1e-5f)
            << name_of(kFilterNames, f) << " at " << l.uv.transpose();
      else
        ASSERT_TRUE(same) << name_of(kFilterNames, f) << " at " << l.uv.transpose() << ": "
                          << a.value.transpose() << " vs " << b.value.transpose();
      ASSERT_EQ(a.lod, b.lod);
    }
    EXPECT_GT(equal, int(ls.size()) / 2) << name_of(kFilterNames, f);
  }
}

std::size_t tile_bytes(int tile, int channels) {
  return (std::size_t(tile) * tile * channels + 1) * sizeof(float);
}

TEST(TextureFile, CachedTilesGiveTheLookupsOfTheStoredLevelsInMemory) {
  const fs::path dir = scratch();
  const Image im = pattern(300, 200, 3, 1);
  write_texture(im, dir / "a.tx");
  for (const Wrap w : kWraps) {
    const TextureLoad resident = load(dir / "a.tx", w);
    ASSERT_TRUE(resident.ok()) << resident.error;
    ASSERT_EQ(resident.texture.storage(), Texture::Storage::resident);
    auto cache = std::make_shared<TileCache>(std::size_t(64) << 20);
    const TextureLoad cached = load(dir / "a.tx", w, cache);
    ASSERT_TRUE(cached.ok()) << cached.error;
    ASSERT_EQ(cached.texture.storage(), Texture::Storage::cached);
    // The levels as maketx stored them (halved, rounded down), not rebuilt.
    ASSERT_EQ(cached.texture.levels(), 9);
    EXPECT_EQ(cached.texture.level_width(3), 37);
    EXPECT_EQ(resident.texture.level_width(3), 37);
    expect_same_lookups(cached.texture, resident.texture, lookups(400, 2));
    EXPECT_TRUE(texture_errors(cached.texture).empty());
    EXPECT_GT(cache->stats().misses, 0u);
  }
}

TEST(TextureFile, BatchedTrilinearLookupsOfACachedTextureAreTheResidentBatchs) {
  // sample(span) on a cached texture takes the batch's lanes (its SIMD LOD) and reads each
  // lookup's texels from its tiles: the resident stored levels' batch, bit for bit, under a
  // budget of a few tiles too.
  const fs::path dir = scratch();
  write_texture(pattern(300, 200, 3, 21), dir / "b.tx", 32);
  for (const Wrap w : kWraps) {
    const TextureLoad resident = load(dir / "b.tx", w);
    const TextureLoad cached =
        load(dir / "b.tx", w, std::make_shared<TileCache>(5 * tile_bytes(32, 3)));
    ASSERT_TRUE(resident.ok() && cached.ok());
    std::vector<TextureLookup> batch;
    for (const Lookup& l : lookups(500, 22))
      batch.push_back({l.uv, l.j});
    batch.push_back({{std::nanf(""), 0.5f}, batch[0].j});  // the one-lookup path's cases too
    batch.push_back({{0.5f, 0.5f}, TextureJacobian<float>{}});
    std::vector<TextureSample> a(batch.size()), b(batch.size());
    FilterOptions o;
    o.filter = Filter::trilinear;
    cached.texture.sample(batch, a, o);
    resident.texture.sample(batch, b, o);
    for (std::size_t k = 0; k < batch.size(); ++k) {
      ASSERT_TRUE((a[k].value == b[k].value).all()) << k << " " << batch[k].uv.transpose();
      ASSERT_EQ(a[k].lod, b[k].lod) << k;
      ASSERT_EQ(a[k].status, b[k].status) << k;
    }
  }
}

TEST(TextureFile, LevelZeroIsTheUntiledImage) {
  const fs::path dir = scratch();
  const Image im = pattern(200, 130, 4, 3);
  write_texture(im, dir / "b.tx", 64);
  ASSERT_EQ(save_image(im, (dir / "b.exr").string()), "");  // untiled, float
  auto cache = std::make_shared<TileCache>(std::size_t(16) << 20);
  const TextureLoad cached = load(dir / "b.tx", Wrap::repeat, cache);
  const TextureLoad untiled = load(dir / "b.exr", Wrap::repeat, cache);
  ASSERT_TRUE(cached.ok() && untiled.ok()) << cached.error << untiled.error;
  EXPECT_EQ(untiled.texture.storage(), Texture::Storage::resident);  // untiled: as ever
  for (const Lookup& l : lookups(300, 4))
    for (const Filter f : {Filter::nearest, Filter::bilinear}) {
      FilterOptions o;
      o.filter = f;
      EXPECT_TRUE(
          (cached.texture.sample(l.uv, l.j, o).value == untiled.texture.sample(l.uv, l.j, o).value)
              .all());
    }
  // Texel by texel, across tile edges.
  for (int y = 0; y < im.height; y += 7)
    for (int x = 0; x < im.width; x += 3)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(cached.texture.texel(0, x, y)(c), im.at(x, y, c));
}

// An EXR header is looked at before OpenEXR opens the file, which allocates what the header
// claims: the exr fuzzer's finding (a 200-byte file whose string attribute claims 1.7 GB, which
// OpenEXR's C++ library allocated), and a real tiled file whose data window
// is patched to claim 2²⁰ × 2²⁰ pixels in 16² tiles (4 G tiles: the offset table alone 32 GB).
TEST(TextureFile, AnExrHeaderClaimingTooMuchIsRefusedBeforeOpenExrAllocatesIt) {
  const std::string finding = std::string(DGTEX_TEXTURE_DATA) + "/fuzz-exr-attribute-size.exr";
  for (const std::string& e : {load_image(finding).error, load_texture(finding).error}) {
    EXPECT_EQ(e, finding +
                     ": its header's attribute Exiv:ImageHistory claims 1768882176 bytes, "
                     "more than the file holds");
  }
  const fs::path dir = scratch();
  const Image im = pattern(40, 30, 3, 7);
  write_texture(im, dir / "window.exr", 16);  // a tiled, MIP-mapped EXR
  std::string bytes;
  {
    std::ifstream in(dir / "window.exr", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string key("dataWindow\0box2i\0", 17);
  const std::size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::int32_t window[4] = {0, 0, (1 << 20) - 1, (1 << 20) - 1};
  std::memcpy(&bytes[at + key.size() + 4], window, sizeof window);  // little-endian, as EXR
  std::ofstream(dir / "huge.exr", std::ios::binary) << bytes;
  const std::string huge = (dir / "huge.exr").string();
  EXPECT_NE(load_image(huge).error.find("huge.exr: its header claims 1048576x1048576 pixels in"),
            std::string::npos)
      << load_image(huge).error;
  EXPECT_NE(load_texture(huge).error.find("chunks, over the bound of 16777216"), std::string::npos);
  // The unpatched file, and EXRs in general, are read as before.
  EXPECT_TRUE(load_texture((dir / "window.exr").string()).ok());
  // A scanline EXR (OIIO writes zip, 16 lines a chunk) patched to 8 × 2³⁰ rows: 2²⁶ chunks.
  ASSERT_EQ(save_image(im, (dir / "lines.exr").string()), "");
  {
    std::ifstream in(dir / "lines.exr", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t lines_at = bytes.find(key);
  ASSERT_NE(lines_at, std::string::npos);
  const std::int32_t tall[4] = {0, 0, 7, (1 << 30) - 1};
  std::memcpy(&bytes[lines_at + key.size() + 4], tall, sizeof tall);
  std::ofstream(dir / "tall.exr", std::ios::binary) << bytes;
  EXPECT_NE(load_image((dir / "tall.exr").string())
                .error.find("its header claims 8x1073741824 pixels in 67108864 chunks"),
            std::string::npos)
      << load_image((dir / "tall.exr").string()).error;
  EXPECT_TRUE(load_image((dir / "lines.exr").string()).ok());
}

// A texture read whole is budgeted in texels before anything is read: an untiled file by its
// size, a MIP-mapped one by all its levels together; a tiled file through a cache is not read
// whole, so its size is not held against the budget.
TEST(TextureFile, TheTexelBudgetRefusesAFileBeforeReadingIt) {
  const fs::path dir = scratch();
  const Image im = pattern(200, 130, 3, 5);
  write_texture(im, dir / "budget.tx", 64);
  ASSERT_EQ(save_image(im, (dir / "budget.png").string()), "");
  TextureFileOptions o;
  o.max_texels = 200 * 130;  // exactly level 0: the PNG fits, the .tx's levels do not
  EXPECT_TRUE(load_texture((dir / "budget.png").string(), o).ok());
  const TextureLoad mip = load_texture((dir / "budget.tx").string(), o);
  EXPECT_EQ(mip.error, (dir / "budget.tx").string() +
                           ": its 8 levels of 200x130 are over the texture budget of 26000 "
                           "texels (max_texture_texels)");
  o.max_texels = 200 * 130 - 1;
  EXPECT_EQ(load_texture((dir / "budget.png").string(), o).error,
            (dir / "budget.png").string() +
                ": 200x130 is over the texture budget of 25999 texels (max_texture_texels)");
  EXPECT_FALSE(load_image((dir / "budget.png").string(), Transfer::automatic, ImageUse::texture,
                          200 * 130 - 1)
                   .ok());
  EXPECT_TRUE(load_image((dir / "budget.png").string(), Transfer::automatic, ImageUse::data,
                         200 * 130 - 1)
                  .ok());  // data (AOVs) is not a texture
  o.max_texels = 1;
  o.cache = std::make_shared<TileCache>(std::size_t(1) << 20);
  EXPECT_TRUE(load_texture((dir / "budget.tx").string(), o).ok());  // read a tile at a time
}

TEST(TextureFile, ABudgetSmallerThanOneLevelRendersTheSameLookups) {
  const fs::path dir = scratch();
  write_texture(pattern(512, 512, 3, 5), dir / "c.tx", 64);
  const TextureLoad resident = load(dir / "c.tx", Wrap::repeat);
  // Three tiles: level 0 has 64, level 1 16.
  const std::size_t budget = 3 * tile_bytes(64, 3);
  auto cache = std::make_shared<TileCache>(budget);
  const TextureLoad cached = load(dir / "c.tx", Wrap::repeat, cache);
  ASSERT_TRUE(resident.ok() && cached.ok());
  expect_same_lookups(cached.texture, resident.texture, lookups(300, 6));
  const TileCacheStats s = cache->stats();
  EXPECT_LE(s.peak_bytes, budget);
  EXPECT_LE(s.peak_tiles, 3u);
  EXPECT_GT(s.evictions, 0u);
  // No room for even one tile: every lookup reads its tiles afresh, and still agrees.
  auto none = std::make_shared<TileCache>(100);
  const TextureLoad bare = load(dir / "c.tx", Wrap::repeat, none);
  expect_same_lookups(bare.texture, resident.texture, lookups(50, 7));
  EXPECT_EQ(none->stats().peak_tiles, 0u);
}

TEST(TextureFile, TheCacheNeverHoldsMoreThanItsBudgetUnderManyThreads) {
  const fs::path dir = scratch();
  write_texture(pattern(640, 480, 3, 8), dir / "d.tx", 32);
  const TextureLoad resident = load(dir / "d.tx", Wrap::mirror);
  const std::size_t budget = 7 * tile_bytes(32, 3);
  auto cache = std::make_shared<TileCache>(budget);
  const TextureLoad cached = load(dir / "d.tx", Wrap::mirror, cache);
  ASSERT_TRUE(resident.ok() && cached.ok());
  const std::vector<Lookup> ls = lookups(4000, 9);
  std::vector<int> wrong(ls.size(), 0);
  tbb::parallel_for(std::size_t(0), ls.size(), [&](std::size_t k) {
    FilterOptions o;
    o.filter = k % 2 ? Filter::ewa : Filter::trilinear;
    const Eigen::Array4f d = cached.texture.sample(ls[k].uv, ls[k].j, o).value -
                             resident.texture.sample(ls[k].uv, ls[k].j, o).value;
    wrong[k] = !(d.abs().maxCoeff() <= (k % 2 ? 1e-5f : 0.0f));  // as expect_same_lookups
  });
  EXPECT_EQ(std::count(wrong.begin(), wrong.end(), 1), 0);
  const TileCacheStats s = cache->stats();
  EXPECT_LE(s.peak_bytes, budget);
  EXPECT_LE(s.peak_tiles, 7u);
  EXPECT_LE(s.bytes, budget);
}

TEST(TextureFile, ByteTexturesDecodeAsTheirUntiledImage) {
  const fs::path dir = scratch();
  Image im = pattern(100, 90, 3, 10);
  // 8-bit sRGB data: the PNG and the .tx hold the same bytes; both decode to the same linear.
  ASSERT_EQ(save_image(im, (dir / "e.png").string()), "");
  const ImageLoad png = load_image((dir / "e.png").string());
  ASSERT_TRUE(png.ok());
  OIIO::ImageBuf src((dir / "e.png").string());
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = 32;
  ASSERT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, src,
                                               (dir / "e.tx").string(), config));
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  const TextureLoad tx = load(dir / "e.tx", Wrap::clamp, cache);
  ASSERT_TRUE(tx.ok()) << tx.error;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(tx.texture.texel(0, x, y)(c), png.image.at(x, y, c)) << x << "," << y;
}

// ---- UDIM ----

/// A tile whose texels are `value` plus a ramp along u (so that clamping is visible).
Image udim_tile(float value, int channels = 3) {
  Image im = make_image(64, 64, channels);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < channels; ++c)
        im.at(x, y, c) = value + 0.001f * x;
  return im;
}

TEST(TextureFile, UdimTilesAreChosenByUvAndClampAtTheirEdges) {
  const fs::path dir = scratch();
  write_texture(udim_tile(0.1f), dir / "col.1001.tx", 32);
  write_texture(udim_tile(0.5f), dir / "col.1002.tx", 32);
  write_texture(udim_tile(0.9f), dir / "col.1011.tx", 32);
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  TextureFileOptions o;
  o.cache = cache;
  o.missing_color << 1, 0, 1, 0;
  const TextureLoad set = load_texture((dir / "col.<UDIM>.tx").string(), o);
  ASSERT_TRUE(set.ok()) << set.error;
  EXPECT_EQ(set.texture.storage(), Texture::Storage::udim);
  const TextureLoad t1001 = load(dir / "col.1001.tx", Wrap::clamp, cache);
  const TextureLoad t1011 = load(dir / "col.1011.tx", Wrap::clamp, cache);
  FilterOptions bilinear;
  bilinear.filter = Filter::bilinear;
  const auto at = [&](const Texture& t, float u, float v, const FilterOptions& f) {
    return t.sample({u, v}, test::jacobian(1e-3f, 0, 0, 1e-3f), f).value;
  };
  // Tile selection: 1001 + ⌊u⌋ + 10⌊v⌋, (u, v) within the tile.
  EXPECT_NEAR(at(set.texture, 0.5f, 0.5f, bilinear)(0), 0.1f + 0.001f * 31.5f, 1e-6);
  EXPECT_NEAR(at(set.texture, 1.5f, 0.5f, bilinear)(0), 0.5f + 0.001f * 31.5f, 1e-6);
  EXPECT_NEAR(at(set.texture, 0.25f, 1.5f, bilinear)(1), 0.9f + 0.001f * 15.5f, 1e-6);
  EXPECT_TRUE(
      (at(set.texture, 0.3f, 1.7f, bilinear) == at(t1011.texture, 0.3f, 0.7f, bilinear)).all());
  // At a tile's edge a wide footprint stays in its tile (clamped): the lookup on the tile
  // alone, and nothing of the neighbour (0.5 + ...) mixes in.
  FilterOptions ewa;
  ewa.filter = Filter::ewa;
  const TextureJacobian<float> wide = test::jacobian(0.05f, 0, 0, 0.05f);
  const Eigen::Array4f edge = set.texture.sample({0.999f, 0.5f}, wide, ewa).value;
  EXPECT_TRUE((edge == t1001.texture.sample({0.999f, 0.5f}, wide, ewa).value).all());
  EXPECT_LT(edge(0), 0.1f + 0.001f * 64);
  // A missing tile: the missing colour, one warning however many lookups.
  for (int k = 0; k < 10; ++k) {
    const Eigen::Array4f m = at(set.texture, 2.5f, 0.5f, bilinear);
    EXPECT_EQ(m(0), 1);
    EXPECT_EQ(m(1), 0);
    EXPECT_EQ(m(2), 1);
  }
  (void)at(set.texture, 0.5f, 3.5f, bilinear);  // 1031: missing too
  const std::vector<std::string> w = texture_warnings(set.texture);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("1003"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("col.1003.tx"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("1031"), std::string::npos) << w[1];
  // Resident tiles (no cache) read the same.
  const TextureLoad resident = load_texture((dir / "col.<UDIM>.tx").string());
  ASSERT_TRUE(resident.ok());
  EXPECT_TRUE((at(resident.texture, 1.2f, 0.3f, ewa) == at(set.texture, 1.2f, 0.3f, ewa)).all());
}

TEST(TextureFile, AMismatchedUdimSetNamesBothFiles) {
  const fs::path dir = scratch();
  write_texture(udim_tile(0.1f, 3), dir / "m.1001.tx", 32);
  write_texture(udim_tile(0.1f, 4), dir / "m.1002.tx", 32);
  const TextureLoad set = load_texture((dir / "m.<UDIM>.tx").string());
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.error.find("m.1001.tx"), std::string::npos) << set.error;
  EXPECT_NE(set.error.find("m.1002.tx"), std::string::npos) << set.error;
  const TextureLoad none = load_texture((dir / "nothing.<UDIM>.tx").string());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error.find("no UDIM tiles"), std::string::npos) << none.error;
}

// ---- bad files ----

/// Every lookup's value is finite, whatever the file held.
void expect_finite_lookups(const Texture& t) {
  for (const Filter f : kAll)
    for (const Lookup& l : lookups(100, 11)) {
      FilterOptions o;
      o.filter = f;
      ASSERT_TRUE(t.sample(l.uv, l.j, o).value.isFinite().all()) << name_of(kFilterNames, f);
    }
}

/// The texture's first error, after lookups everywhere.
std::string first_error(const Texture& t) {
  expect_finite_lookups(t);
  const std::vector<std::string> e = texture_errors(t);
  return e.empty() ? "" : e[0];
}

TEST(TextureFile, ATruncatedFileNamesTheFileAndTheTile) {
  const fs::path dir = scratch();
  // OpenEXR keeps its header and tile offsets first: cut off, its last tiles are gone.
  write_texture(pattern(256, 256, 3, 12), dir / "t.exr", 32);
  fs::resize_file(dir / "t.exr", fs::file_size(dir / "t.exr") / 2);
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  const TextureLoad t = load(dir / "t.exr", Wrap::repeat, cache);
  if (!t.ok()) {  // refused whole: the file named
    EXPECT_NE(t.error.find("t.exr"), std::string::npos) << t.error;
    return;
  }
  const std::string e = first_error(t.texture);
  ASSERT_NE(e, "");
  EXPECT_NE(e.find("t.exr"), std::string::npos) << e;
  EXPECT_NE(e.find("tile ("), std::string::npos) << e;
  EXPECT_NE(e.find("level "), std::string::npos) << e;
}

TEST(TextureFile, ACorruptTileNamesTheFileAndTheTile) {
  const fs::path dir = scratch();
  write_texture(pattern(256, 256, 3, 13), dir / "k.exr", 32);
  {  // garbage over the middle of the tile data
    std::fstream f(dir / "k.exr", std::ios::in | std::ios::out | std::ios::binary);
    const auto size = fs::file_size(dir / "k.exr");
    f.seekp(std::streamoff(size / 3));
    std::mt19937 g(1);
    for (std::uintmax_t k = 0; k < size / 3; ++k)
      f.put(char(g()));
  }
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  const TextureLoad t = load(dir / "k.exr", Wrap::repeat, cache);
  if (!t.ok()) {
    EXPECT_NE(t.error.find("k.exr"), std::string::npos) << t.error;
    return;
  }
  const std::string e = first_error(t.texture);
  ASSERT_NE(e, "");
  EXPECT_NE(e.find("k.exr"), std::string::npos) << e;
  EXPECT_NE(e.find("tile ("), std::string::npos) << e;
}

TEST(TextureFile, AFileChangedOnDiskWhileOpenIsAnErrorNotAMixOfTwoImages) {
  const fs::path dir = scratch();
  write_texture(pattern(256, 256, 3, 14), dir / "c.tx", 32);
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  const TextureLoad t = load(dir / "c.tx", Wrap::repeat, cache);
  ASSERT_TRUE(t.ok());
  write_texture(pattern(256, 256, 3, 15), dir / "c.tx", 32);
  fs::last_write_time(dir / "c.tx", fs::last_write_time(dir / "c.tx") + std::chrono::seconds(5));
  const std::string e = first_error(t.texture);
  EXPECT_NE(e.find("c.tx"), std::string::npos) << e;
  EXPECT_NE(e.find("changed on disk"), std::string::npos) << e;
  EXPECT_NE(e.find("tile ("), std::string::npos) << e;
}

TEST(TextureFile, LevelsOfAnotherChannelCountAreRefusedNamingTheLevel) {
  const fs::path dir = scratch();
  const std::string path = (dir / "mixed.tif").string();
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  std::vector<float> data(64 * 64 * 4, 0.5f);
  OIIO::ImageSpec s0(64, 64, 3, OIIO::TypeDesc::FLOAT), s1(32, 32, 4, OIIO::TypeDesc::FLOAT);
  for (OIIO::ImageSpec* s : {&s0, &s1}) {
    s->tile_width = s->tile_height = 32;
    s->attribute("textureformat", "Plain Texture");  // later subimages are MIP levels
  }
  ASSERT_TRUE(out->open(path, s0) && out->write_image(OIIO::TypeDesc::FLOAT, data.data()) &&
              out->open(path, s1, OIIO::ImageOutput::AppendSubimage) &&
              out->write_image(OIIO::TypeDesc::FLOAT, data.data()) && out->close());
  for (const bool cached : {false, true}) {
    const TextureLoad t =
        load(path, Wrap::repeat, cached ? std::make_shared<TileCache>(1 << 20) : nullptr);
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error.find("mixed.tif: level 1: 4 channels where level 0 has 3"), std::string::npos)
        << t.error;
  }
}

TEST(TextureFile, NonFiniteTexelsInATileAreAnErrorNamingTheTile) {
  const fs::path dir = scratch();
  Image im = pattern(128, 128, 3, 16);
  im.at(100, 20, 1) = std::numeric_limits<float>::quiet_NaN();  // in level 0's tile (3, 0)
  write_texture(im, dir / "n.tx", 32);
  const TextureLoad whole = load(dir / "n.tx", Wrap::repeat);
  ASSERT_FALSE(whole.ok());
  EXPECT_NE(whole.error.find("n.tx: level 0: non-finite"), std::string::npos) << whole.error;
  auto cache = std::make_shared<TileCache>(std::size_t(8) << 20);
  const TextureLoad t = load(dir / "n.tx", Wrap::repeat, cache);
  ASSERT_TRUE(t.ok());
  bool found = false;
  expect_finite_lookups(t.texture);
  for (int y = 0; y < 128; ++y)  // touch every tile of level 0
    for (int x = 0; x < 128; ++x)
      ASSERT_TRUE(t.texture.texel(0, x, y).isFinite().all());
  for (const std::string& e : texture_errors(t.texture))
    found |= e.find("n.tx: level 0, tile (3, 0)") != std::string::npos &&
             e.find("non-finite") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(TextureFile, EwaOnStoredBoxLevelsStaysNearTheExactGaussianAverage) {
  // Levels as maketx stores them: each the 2×2 box average of the one before (made here, not
  // by dgtex's pyramid). EWA's sum over a coarse stored level, after subtracting the level's
  // own blur ((s² − 1)/12 level-0 texels² a step of s, ¼ for 2:1), against the Gaussian the
  // pixel asks for (σ² JᵀJ plus the bilinear tent's 1/6) summed over level 0 by brute force,
  // on white noise. A box level is not a Gaussian one: the worst of 20 is 0.0097 (at 16 texels
  // a pixel), where dgtex's own tent pyramid stays under 0.0025 (texture_test.cpp); the box's
  // shape dominates, so the variance subtracted hardly matters (0 gives 0.0088, ½ of it
  // 0.0091, twice 0.0105).
  std::mt19937 g(606);
  std::uniform_real_distribution<float> unit(0, 1);
  const int n = 256;
  std::vector<Image> levels{make_image(n, n, 1)};
  for (float& t : levels[0].texels)
    t = unit(g);
  while (levels.back().width > 1) {
    const Image& a = levels.back();
    Image b = make_image(a.width / 2, a.height / 2, 1);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        b.at(x, y, 0) = (a.at(2 * x, 2 * y, 0) + a.at(2 * x + 1, 2 * y, 0) +
                         a.at(2 * x, 2 * y + 1, 0) + a.at(2 * x + 1, 2 * y + 1, 0)) /
                        4;
    levels.push_back(std::move(b));
  }
  const Texture t = Texture::from_levels(levels, Wrap::repeat, Wrap::repeat);
  for (const double scale : {4.0, 16.0, 64.0}) {
    double worst = 0;
    for (int k = 0; k < 20; ++k) {
      const float u = unit(g), v = unit(g), a = 6.2831853f * unit(g);
      Mat2<float> jt;  // texels per pixel, anisotropy 2
      jt << float(scale * std::cos(a)), float(scale * std::sin(a)),
          float(-0.5 * scale * std::sin(a)), float(0.5 * scale * std::cos(a));
      const TextureSample s = t.sample(
          {u, v}, test::jacobian(jt(0, 0) / n, -jt(0, 1) / n, jt(1, 0) / n, -jt(1, 1) / n));
      worst =
          std::max(worst, std::abs(double(s.value(0)) - test::gaussian_average(t, n, u, v, jt, 3)));
    }
    EXPECT_LT(worst, 0.015) << "scale " << scale;
  }
}

TEST(TextureFile, StoredLevelsThatGrowOrDifferAreRefused) {
  std::vector<Image> grow{make_image(4, 4, 3), make_image(8, 4, 3)};
  EXPECT_THROW(Texture::from_levels(grow, Wrap::repeat, Wrap::repeat), std::invalid_argument);
  std::vector<Image> mixed{make_image(4, 4, 3), make_image(2, 2, 1)};
  EXPECT_THROW(Texture::from_levels(mixed, Wrap::repeat, Wrap::repeat), std::invalid_argument);
  EXPECT_THROW(Texture::from_levels({}, Wrap::repeat, Wrap::repeat), std::invalid_argument);
  const TextureLoad missing = load_texture("/nonexistent/dir/x.tx");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("/nonexistent/dir/x.tx: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace dgtex
