// Mesh tangents and curvature on generated tori (issue: 1,048,576 triangles;
// MikkTSpace's reference implementation takes 1.9 s there, a corrected Rusinkiewicz ≈ 0.35 s).
// Three sizes show the scaling. Tessellation is setup, not timed.
#include <benchmark/benchmark.h>

#include <tbb/task_arena.h>

#include <map>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/curvature.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/mesh/tangents.hpp"
#include "dgtex/mesh/tessellate.hpp"

namespace {

const dgtex::Mesh& torus(int nu) {
  static std::map<int, dgtex::Mesh> cache;
  auto it = cache.find(nu);
  if (it == cache.end()) {
    dgtex::TessellateOptions o;
    o.periodic_v = true;
    it = cache.emplace(nu, dgtex::tessellate(dgtex::Torus<double>{3, 1}, nu, nu / 2, o)).first;
  }
  return it->second;
}

void BM_MeshTangents(benchmark::State& state) {
  const dgtex::Mesh& m = torus(int(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(dgtex::vertex_tangents(m));
  state.counters["triangles"] = double(m.triangles.size());
}

/// MikkTSpace through the Mesh entry point (float conversion and the corner mapping included).
void BM_MeshTangentsMikkTSpace(benchmark::State& state) {
  const dgtex::Mesh& m = torus(int(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(dgtex::mikktspace_tangents(m));
  state.counters["triangles"] = double(m.triangles.size());
}

/// Curvature on range(1) threads (a oneTBB arena of that many): its face pass and its
/// per-vertex sums run in parallel, with the same bits on any number of threads.
void BM_MeshCurvature(benchmark::State& state) {
  const dgtex::Mesh& m = torus(int(state.range(0)));
  tbb::task_arena arena(int(state.range(1)));
  for (auto _ : state)
    arena.execute([&] { benchmark::DoNotOptimize(dgtex::vertex_curvatures(m)); });
  state.counters["triangles"] = double(m.triangles.size());
}

}  // namespace

BENCHMARK(BM_MeshTangents)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshTangentsMikkTSpace)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshCurvature)
    ->ArgsProduct({{256, 512, 1024}, {1, 2}})
    ->ArgNames({"nu", "threads"})
    ->Unit(benchmark::kMillisecond);
