// The renderer on its built-in scene (1280×720, 1 spp, 2 threads): EWA against bilinear, i.e.
// what footprint filtering costs in a whole frame. Peak memory (ru_maxrss) is reported as a
// counter. Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"

namespace {

using namespace dgtex;
using namespace dgtex::render;

void BM_DefaultScene(benchmark::State& state) {
  SceneParse p = default_scene();
  p.scene.render.filter.filter = Filter(state.range(0));
  const WorldLoad w = World::load(p.scene);
  if (!w.ok()) {
    state.SkipWithError(w.error.c_str());
    return;
  }
  RenderSettings settings;
  settings.threads = 2;
  for (auto _ : state) {
    const Frame f = render_frame(*w.world, settings);
    benchmark::DoNotOptimize(f.color.texels.data());
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_MiB"] = double(usage.ru_maxrss) / 1024;
  state.counters["Mpixel/s"] =
      benchmark::Counter(1280.0 * 720 / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DefaultScene)
    ->ArgName("filter")
    ->Arg(int(Filter::bilinear))
    ->Arg(int(Filter::trilinear))
    ->Arg(int(Filter::anisotropic))
    ->Arg(int(Filter::ewa))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3);

}  // namespace
