// Lookups per second per core, dgtex filters against OpenImageIO's TextureSystem in the same
// binary and run: a 2048² float RGB texture (the checker-plane scene's texture), fed the
// scene's (u, v) and Jacobians in scanline order ("coherent") and shuffled ("random").
#include <benchmark/benchmark.h>

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "dgtex/texture/texture.hpp"
#include "texture_scenes.hpp"

namespace {

using namespace dgtex;

struct Fixture {
  bench::Scene scene = bench::make_scene("checker-plane", 2048);
  Texture texture{scene.texture, Wrap::repeat};
  std::vector<bench::Lookup> coherent = scene.lookups();
  std::vector<bench::Lookup> random;
  OIIO::TextureSystem* ts = nullptr;
  OIIO::TextureSystem::TextureHandle* handle = nullptr;

  Fixture() {
    random = coherent;
    std::shuffle(random.begin(), random.end(), std::mt19937_64(9));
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
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void dgtex_lookups(benchmark::State& state, Filter filter, bool shuffled) {
  Fixture& f = fixture();
  const auto& ls = shuffled ? f.random : f.coherent;
  FilterOptions o;
  o.filter = filter;
  std::size_t i = 0;
  for (auto _ : state) {
    const bench::Lookup& l = ls[i++ % ls.size()];
    benchmark::DoNotOptimize(f.texture.sample(l.uv, l.j, o));
  }
  state.SetItemsProcessed(state.iterations());
}

void oiio_lookups(benchmark::State& state, OIIO::TextureOpt::MipMode mip, bool shuffled) {
  Fixture& f = fixture();
  const auto& ls = shuffled ? f.random : f.coherent;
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

}  // namespace

BENCHMARK_CAPTURE(dgtex_lookups, bilinear_coherent, Filter::bilinear, false);
BENCHMARK_CAPTURE(dgtex_lookups, trilinear_coherent, Filter::trilinear, false);
BENCHMARK_CAPTURE(dgtex_lookups, trilinear_random, Filter::trilinear, true);
BENCHMARK_CAPTURE(dgtex_lookups, anisotropic_coherent, Filter::anisotropic, false);
BENCHMARK_CAPTURE(dgtex_lookups, anisotropic_random, Filter::anisotropic, true);
BENCHMARK_CAPTURE(dgtex_lookups, sat_coherent, Filter::sat, false);
BENCHMARK_CAPTURE(dgtex_lookups, sat_random, Filter::sat, true);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_coherent, Filter::ewa, false);
BENCHMARK_CAPTURE(dgtex_lookups, ewa_random, Filter::ewa, true);
BENCHMARK_CAPTURE(oiio_lookups, trilinear_coherent, OIIO::TextureOpt::MipModeTrilinear, false);
BENCHMARK_CAPTURE(oiio_lookups, trilinear_random, OIIO::TextureOpt::MipModeTrilinear, true);
BENCHMARK_CAPTURE(oiio_lookups, aniso_coherent, OIIO::TextureOpt::MipModeAniso, false);
BENCHMARK_CAPTURE(oiio_lookups, aniso_random, OIIO::TextureOpt::MipModeAniso, true);
