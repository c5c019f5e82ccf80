// Lookups per second per core, dgtex filters against OpenImageIO's TextureSystem in the same
// binary and run: a 2048² float RGB texture (the checker-plane scene's texture), fed the
// scene's (u, v) and Jacobians in scanline order ("coherent") and shuffled ("random"). The
// "cached" rows read the very .tx file OIIO reads, through dgtex's tile cache with OIIO's
// budget (1 GiB: the frame's working set fits), as a Texture and through dgtex::TextureSystem's
// OIIO-shaped call.
#include <benchmark/benchmark.h>

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "dgtex/shading/texture_system.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/texture_file.hpp"
#include "texture_scenes.hpp"

namespace {

using namespace dgtex;

struct Fixture {
  bench::Scene scene = bench::make_scene("checker-plane", 2048);
  Texture texture{scene.texture, Wrap::repeat};
  std::vector<bench::Lookup> coherent = scene.lookups();
  std::vector<bench::Lookup> random;
  /// The random lookups split by EWA's LOD: > 0, the minified ones (the texture's own
  /// filtering; 2.5 % of the scene's lookups, but ~1450 texels each), and 0, the magnified ones
  /// (the bilinear reconstruction, blended with EWA at level 0 as the footprint grows).
  std::vector<bench::Lookup> random_minified, random_magnified;
  std::vector<bench::Lookup> coherent_minified;             ///< the minified ones in scanline order
  std::vector<TextureLookup> coherent_batch, random_batch;  ///< the same lookups, for sample(span)
  OIIO::TextureSystem* ts = nullptr;
  OIIO::TextureSystem::TextureHandle* handle = nullptr;
  Texture cached;  ///< the .tx through dgtex's tile cache
  dgtex::TextureSystem* dts = nullptr;
  dgtex::TextureSystem::TextureHandle* dhandle = nullptr;
  /// OIIO's ImageCache on the same file, float tiles: what a cache built on it would read.
  OIIO::ImageCache* ic = nullptr;
  OIIO::ImageCache::ImageHandle* ic_handle = nullptr;

  Fixture() {
    random = coherent;
    std::shuffle(random.begin(), random.end(), std::mt19937_64(9));
    for (const auto& l : coherent)
      coherent_batch.push_back({l.uv, l.j});
    for (const auto& l : random)
      random_batch.push_back({l.uv, l.j});
    FilterOptions ewa;
    ewa.filter = Filter::ewa;
    for (const auto& l : random)
      (texture.sample(l.uv, l.j, ewa).lod > 0 ? random_minified : random_magnified).push_back(l);
    for (const auto& l : coherent)
      if (texture.sample(l.uv, l.j, ewa).lod > 0) coherent_minified.push_back(l);
    const std::string tx =
        (std::filesystem::temp_directory_path() / "dgtex_bench_checker.exr").string();
    OIIO::ImageBuf buf(
        OIIO::ImageSpec(scene.texture.width, scene.texture.height, 3, OIIO::TypeDesc::FLOAT),
        scene.texture.texels.data());
    OIIO::ImageSpec config;
    config.tile_width = config.tile_height = 64;
    OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, tx, config);
    ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 1024.0f);
    handle = ts->get_texture_handle(OIIO::ustring(tx));
    TextureFileOptions o;
    o.cache = std::make_shared<TileCache>(std::size_t(1024) << 20);
    TextureLoad l = load_texture(tx, o);
    if (!l.ok()) throw std::runtime_error(l.error);
    cached = std::move(l.texture);
    dts = dgtex::TextureSystem::create();
    dts->attribute("max_memory_MB", 1024);
    dhandle = dts->get_texture_handle(tx);
    ic = OIIO::ImageCache::create(false);
    ic->attribute("max_memory_MB", 1024.0f);
    ic->attribute("forcefloat", 1);
    ic_handle = ic->get_image_handle(OIIO::ustring(tx));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

FilterOptions options(Filter filter, float ewa_minor_texels = 1, float ewa_cutoff = 3,
                      float max_anisotropy = 16) {
  FilterOptions o;
  o.filter = filter;
  o.ewa_minor_texels = ewa_minor_texels;
  o.ewa_cutoff = ewa_cutoff;
  o.max_anisotropy = max_anisotropy;
  return o;
}

/// Which of the fixture's lookups a benchmark reads.
enum class Order { coherent, random, coherent_minified, random_minified, random_magnified };

const std::vector<bench::Lookup>& lookups(const Fixture& f, Order order) {
  switch (order) {
    case Order::coherent:
      return f.coherent;
    case Order::random:
      return f.random;
    case Order::coherent_minified:
      return f.coherent_minified;
    case Order::random_minified:
      return f.random_minified;
    default:
      return f.random_magnified;
  }
}

void dgtex_lookups(benchmark::State& state, FilterOptions o, Order order) {
  Fixture& f = fixture();
  const auto& ls = lookups(f, order);
  std::size_t i = 0;
  for (auto _ : state) {
    const bench::Lookup& l = ls[i++ % ls.size()];
    benchmark::DoNotOptimize(f.texture.sample(l.uv, l.j, o));
  }
  state.SetItemsProcessed(state.iterations());
}

/// The batched API, `chunk` lookups per call (a renderer's tile row, say), counted per lookup.
void dgtex_batched_lookups(benchmark::State& state, Filter filter, bool shuffled,
                           bool cached = false) {
  Fixture& f = fixture();
  const Texture& texture = cached ? f.cached : f.texture;
  const auto& ls = shuffled ? f.random_batch : f.coherent_batch;
  FilterOptions o;
  o.filter = filter;
  constexpr std::size_t chunk = 64;
  std::vector<TextureSample> out(chunk);
  std::size_t first = 0;
  for (auto _ : state) {
    if (first + chunk > ls.size()) first = 0;
    texture.sample(std::span(ls).subspan(first, chunk), std::span(out), o);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    first += chunk;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * chunk));
}

/// The .tx through dgtex's tile cache, one lookup a call or `sample(span)` (per lookup).
void cached_lookups(benchmark::State& state, FilterOptions o, Order order) {
  Fixture& f = fixture();
  const auto& ls = lookups(f, order);
  for (const auto& l : ls)  // warm the tile cache, as OIIO's below
    benchmark::DoNotOptimize(f.cached.sample(l.uv, l.j, o));
  std::size_t i = 0;
  for (auto _ : state) {
    const bench::Lookup& l = ls[i++ % ls.size()];
    benchmark::DoNotOptimize(f.cached.sample(l.uv, l.j, o));
  }
  state.SetItemsProcessed(state.iterations());
}

/// The texels of each lookup's bilinear 2×2 box at level 0 from OIIO's ImageCache: by
/// get_pixels (a copy into the caller's buffer, as a filter on it would read them), or the
/// tile holding them by get_tile/tile_pixels/release_tile. Against cached_lookups/bilinear: the
/// same texels fetched plus the bilinear arithmetic, through dgtex's cache.
void imagecache_texels(benchmark::State& state, bool whole_tile, Order order) {
  Fixture& f = fixture();
  const auto& ls = lookups(f, order);
  OIIO::ImageCache::Perthread* thread = f.ic->get_perthread_info();
  const int w = f.scene.texture.width, h = f.scene.texture.height;
  const auto box = [&](const bench::Lookup& l) {
    const float u = l.uv(0) - std::floor(l.uv(0)), v = l.uv(1) - std::floor(l.uv(1));
    const int x = std::clamp(int(u * w - 0.5f), 0, w - 2),
              y = std::clamp(int((1 - v) * h - 0.5f), 0, h - 2);
    return std::pair{x, y};
  };
  float px[12];
  for (const auto& l : ls) {  // warm
    const auto [x, y] = box(l);
    f.ic->get_pixels(f.ic_handle, thread, 0, 0, x, x + 2, y, y + 2, 0, 1, 0, 3,
                     OIIO::TypeDesc::FLOAT, px);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto [x, y] = box(ls[i++ % ls.size()]);
    if (whole_tile) {
      OIIO::ImageCache::Tile* t = f.ic->get_tile(f.ic_handle, thread, 0, 0, x, y, 0);
      OIIO::TypeDesc format;
      benchmark::DoNotOptimize(f.ic->tile_pixels(t, format));
      f.ic->release_tile(t);
    } else {
      f.ic->get_pixels(f.ic_handle, thread, 0, 0, x, x + 2, y, y + 2, 0, 1, 0, 3,
                       OIIO::TypeDesc::FLOAT, px);
      benchmark::DoNotOptimize(px);
    }
  }
  state.SetItemsProcessed(state.iterations());
}

/// dgtex::TextureSystem's OIIO-shaped calls on the .tx: one lookup a call, or its 16-wide
/// batch (`batched`), with TextureOpt's filter `filter`.
void system_lookups(benchmark::State& state, Filter filter, bool batched, Order order) {
  Fixture& f = fixture();
  const auto& ls = lookups(f, order);
  dgtex::TextureSystem::Perthread* thread = f.dts->get_perthread_info();
  TextureOpt opt;
  opt.filter = filter;
  opt.anisotropic = 16;
  opt.swrap = opt.twrap = TextureOpt::Wrap::periodic;
  float rgb[3 * kTextureBatchWidth];
  for (const auto& l : ls)
    f.dts->texture(f.dhandle, thread, opt, l.uv(0), 1 - l.uv(1), l.j.duv_dij(0, 0),
                   -l.j.duv_dij(0, 1), l.j.duv_dij(1, 0), -l.j.duv_dij(1, 1), 3, rgb);
  constexpr int w = kTextureBatchWidth;
  float s[w], t[w], dsdx[w], dtdx[w], dsdy[w], dtdy[w];
  std::size_t i = 0;
  for (auto _ : state) {
    if (!batched) {
      const bench::Lookup& l = ls[i++ % ls.size()];
      const Mat2<float>& j = l.j.duv_dij;
      f.dts->texture(f.dhandle, thread, opt, l.uv(0), 1 - l.uv(1), j(0, 0), -j(0, 1), j(1, 0),
                     -j(1, 1), 3, rgb);
      benchmark::DoNotOptimize(rgb);
      continue;
    }
    if (i + w > ls.size()) i = 0;
    for (int k = 0; k < w; ++k) {
      const bench::Lookup& l = ls[i + std::size_t(k)];
      const Mat2<float>& j = l.j.duv_dij;
      s[k] = l.uv(0), t[k] = 1 - l.uv(1);
      dsdx[k] = j(0, 0), dtdx[k] = -j(0, 1), dsdy[k] = j(1, 0), dtdy[k] = -j(1, 1);
    }
    f.dts->texture(f.dhandle, thread, opt, kRunMaskOn, s, t, dsdx, dtdx, dsdy, dtdy, 3, rgb);
    benchmark::DoNotOptimize(rgb);
    i += w;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * (batched ? w : 1)));
}

void oiio_lookups(benchmark::State& state, OIIO::TextureOpt::MipMode mip, Order order) {
  Fixture& f = fixture();
  const auto& ls = lookups(f, order);
  OIIO::TextureSystem::Perthread* thread = f.ts->get_perthread_info();
  OIIO::TextureOpt opt;
  opt.mipmode = mip;
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  float rgb[3];
  for (const auto& l : ls)  // warm the tile cache
    f.ts->texture(f.handle, thread, opt, l.uv(0), 1 - l.uv(1), l.j.duv_dij(0, 0),
                  -l.j.duv_dij(0, 1), l.j.duv_dij(1, 0), -l.j.duv_dij(1, 1), 3, rgb);
  std::size_t i = 0;
  for (auto _ : state) {
    const bench::Lookup& l = ls[i++ % ls.size()];
    const Mat2<float>& j = l.j.duv_dij;
    f.ts->texture(f.handle, thread, opt, l.uv(0), 1 - l.uv(1), j(0, 0), -j(0, 1), j(1, 0), -j(1, 1),
                  3, rgb);
    benchmark::DoNotOptimize(rgb);
  }
  state.SetItemsProcessed(state.iterations());
}

/// OIIO's own batched API (Tex::BatchWidth lookups per call), for the batched comparison.
void oiio_batched_lookups(benchmark::State& state, OIIO::Tex::MipMode mip, bool shuffled) {
  Fixture& f = fixture();
  const auto& ls = shuffled ? f.random : f.coherent;
  OIIO::TextureSystem::Perthread* thread = f.ts->get_perthread_info();
  OIIO::TextureOptBatch opt;
  for (int k = 0; k < OIIO::Tex::BatchWidth; ++k)
    opt.sblur[k] = opt.tblur[k] = 0, opt.swidth[k] = opt.twidth[k] = 1;
  opt.mipmode = mip;
  opt.interpmode = OIIO::Tex::InterpMode::Bilinear;
  opt.swrap = opt.twrap = OIIO::Tex::Wrap::Periodic;
  constexpr int w = OIIO::Tex::BatchWidth;
  alignas(64) float s[w], t[w], dsdx[w], dtdx[w], dsdy[w], dtdy[w], rgb[3 * w];
  std::size_t first = 0;
  for (auto _ : state) {
    if (first + w > ls.size()) first = 0;
    for (int k = 0; k < w; ++k) {
      const bench::Lookup& l = ls[first + std::size_t(k)];
      const Mat2<float>& j = l.j.duv_dij;
      s[k] = l.uv(0), t[k] = 1 - l.uv(1);
      dsdx[k] = j(0, 0), dtdx[k] = -j(0, 1), dsdy[k] = j(1, 0), dtdy[k] = -j(1, 1);
    }
    f.ts->texture(f.handle, thread, opt, OIIO::Tex::RunMaskOn, s, t, dsdx, dtdx, dsdy, dtdy, 3,
                  rgb);
    benchmark::DoNotOptimize(rgb);
    first += w;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * w));
}

}  // namespace

BENCHMARK_CAPTURE(dgtex_lookups, bilinear_coherent, options(Filter::bilinear), Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, trilinear_coherent, options(Filter::trilinear), Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, trilinear_random, options(Filter::trilinear), Order::random);
BENCHMARK_CAPTURE(dgtex_batched_lookups, trilinear_coherent, Filter::trilinear, false);
BENCHMARK_CAPTURE(dgtex_batched_lookups, trilinear_random, Filter::trilinear, true);
BENCHMARK_CAPTURE(dgtex_lookups, anisotropic_coherent, options(Filter::anisotropic),
                  Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, anisotropic_random, options(Filter::anisotropic), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, sat_coherent, options(Filter::sat), Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, sat_random, options(Filter::sat), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_coherent, options(Filter::ewa), Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_random, options(Filter::ewa), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_half_texel_coherent, options(Filter::ewa, 0.5f),
                  Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_half_texel_random, options(Filter::ewa, 0.5f), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_cut2_random, options(Filter::ewa, 1, 2), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_cut2_half_texel_coherent, options(Filter::ewa, 0.5f, 2),
                  Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_cut2_half_texel_random, options(Filter::ewa, 0.5f, 2),
                  Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_aniso8_coherent, options(Filter::ewa, 1, 3, 8),
                  Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_aniso8_random, options(Filter::ewa, 1, 3, 8), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, fast_ewa_coherent, FilterOptions::fast_ewa(), Order::coherent);
BENCHMARK_CAPTURE(dgtex_lookups, fast_ewa_random, FilterOptions::fast_ewa(), Order::random);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_coherent_minified, options(Filter::ewa),
                  Order::coherent_minified);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_random_minified, options(Filter::ewa), Order::random_minified);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_half_texel_random_minified, options(Filter::ewa, 0.5f),
                  Order::random_minified);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_random_magnified, options(Filter::ewa),
                  Order::random_magnified);
BENCHMARK_CAPTURE(cached_lookups, bilinear_coherent, options(Filter::bilinear), Order::coherent);
BENCHMARK_CAPTURE(cached_lookups, bilinear_random, options(Filter::bilinear), Order::random);
BENCHMARK_CAPTURE(imagecache_texels, get_pixels_coherent, false, Order::coherent);
BENCHMARK_CAPTURE(imagecache_texels, get_pixels_random, false, Order::random);
BENCHMARK_CAPTURE(imagecache_texels, get_tile_coherent, true, Order::coherent);
BENCHMARK_CAPTURE(imagecache_texels, get_tile_random, true, Order::random);
BENCHMARK_CAPTURE(cached_lookups, trilinear_coherent, options(Filter::trilinear), Order::coherent);
BENCHMARK_CAPTURE(dgtex_batched_lookups, cached_trilinear_coherent, Filter::trilinear, false, true);
BENCHMARK_CAPTURE(dgtex_batched_lookups, cached_trilinear_random, Filter::trilinear, true, true);
BENCHMARK_CAPTURE(cached_lookups, trilinear_random, options(Filter::trilinear), Order::random);
BENCHMARK_CAPTURE(cached_lookups, ewa_coherent, options(Filter::ewa), Order::coherent);
BENCHMARK_CAPTURE(cached_lookups, ewa_random, options(Filter::ewa), Order::random);
BENCHMARK_CAPTURE(cached_lookups, fast_ewa_coherent, FilterOptions::fast_ewa(), Order::coherent);
BENCHMARK_CAPTURE(cached_lookups, fast_ewa_random, FilterOptions::fast_ewa(), Order::random);
BENCHMARK_CAPTURE(cached_lookups, anisotropic_coherent, options(Filter::anisotropic),
                  Order::coherent);
BENCHMARK_CAPTURE(cached_lookups, anisotropic_random, options(Filter::anisotropic), Order::random);
BENCHMARK_CAPTURE(system_lookups, trilinear_coherent, Filter::trilinear, false, Order::coherent);
BENCHMARK_CAPTURE(system_lookups, trilinear_random, Filter::trilinear, false, Order::random);
BENCHMARK_CAPTURE(system_lookups, trilinear_batched_coherent, Filter::trilinear, true,
                  Order::coherent);
BENCHMARK_CAPTURE(system_lookups, trilinear_batched_random, Filter::trilinear, true, Order::random);
BENCHMARK_CAPTURE(system_lookups, anisotropic_coherent, Filter::anisotropic, false,
                  Order::coherent);
BENCHMARK_CAPTURE(system_lookups, anisotropic_random, Filter::anisotropic, false, Order::random);
BENCHMARK_CAPTURE(system_lookups, ewa_coherent, Filter::ewa, false, Order::coherent);
BENCHMARK_CAPTURE(system_lookups, ewa_random, Filter::ewa, false, Order::random);
BENCHMARK_CAPTURE(oiio_lookups, trilinear_coherent, OIIO::TextureOpt::MipModeTrilinear,
                  Order::coherent);
BENCHMARK_CAPTURE(oiio_lookups, trilinear_random, OIIO::TextureOpt::MipModeTrilinear,
                  Order::random);
BENCHMARK_CAPTURE(oiio_lookups, aniso_coherent, OIIO::TextureOpt::MipModeAniso, Order::coherent);
BENCHMARK_CAPTURE(oiio_lookups, aniso_random, OIIO::TextureOpt::MipModeAniso, Order::random);
BENCHMARK_CAPTURE(oiio_lookups, aniso_coherent_minified, OIIO::TextureOpt::MipModeAniso,
                  Order::coherent_minified);
BENCHMARK_CAPTURE(oiio_lookups, aniso_random_minified, OIIO::TextureOpt::MipModeAniso,
                  Order::random_minified);
BENCHMARK_CAPTURE(oiio_lookups, aniso_random_magnified, OIIO::TextureOpt::MipModeAniso,
                  Order::random_magnified);
BENCHMARK_CAPTURE(oiio_batched_lookups, trilinear_coherent, OIIO::Tex::MipMode::Trilinear, false);
BENCHMARK_CAPTURE(oiio_batched_lookups, trilinear_random, OIIO::Tex::MipMode::Trilinear, true);
