// ns per Neighborhood (issue: analytic surfaces ≤ 30 ns; autodiff user surface ≤ 3× its
// analytic twin). Parameters cycle through a fixed table so the work cannot be hoisted.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <span>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/implicit_surfaces.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace {

constexpr int kTable = 1024;

template <class S>
const std::array<dgtex::Vec2<S>, kTable>& parameters() {
  static const auto table = [] {
    std::array<dgtex::Vec2<S>, kTable> t;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> d(0.05, 0.95);
    for (auto& p : t)
      p = dgtex::Vec2<S>(S(d(rng)), S(d(rng)));
    return t;
  }();
  return table;
}

template <class S, class Surface>
void parametric(benchmark::State& state, const Surface& surface) {
  const auto& uv = parameters<S>();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = uv[i++ & (kTable - 1)];
    benchmark::DoNotOptimize(dgtex::neighborhood(surface, p(0), p(1)));
  }
  state.SetItemsProcessed(state.iterations());
}

template <class S>
void BM_Sphere(benchmark::State& s) {
  parametric<S>(s, dgtex::Sphere<S>{});
}
template <class S>
void BM_Torus(benchmark::State& s) {
  parametric<S>(s, dgtex::Torus<S>{});
}
template <class S>
void BM_Bezier(benchmark::State& s) {
  parametric<S>(s, dgtex::BezierPatch<S>::example());
}
template <class S>
void BM_TorusAutodiff(benchmark::State& s) {
  const dgtex::Torus<S> torus;
  parametric<S>(s, dgtex::make_surface([torus](auto u, auto v) { return torus.position(u, v); }));
}
template <class S>
void BM_ImplicitTorus(benchmark::State& state) {
  // Points on the torus, so the neighbourhood is that of the surface itself.
  std::array<dgtex::Vec3<S>, kTable> points;
  const auto& uv = parameters<S>();
  for (int k = 0; k < kTable; ++k)
    points[k] = dgtex::Torus<S>{}.derivatives(uv[k](0), uv[k](1)).position;
  const dgtex::ImplicitTorus<S> torus;
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(dgtex::implicit_neighborhood(torus, points[i++ & (kTable - 1)]));
  state.SetItemsProcessed(state.iterations());
}

/// The surface-independent kernel alone: neighborhood_from_derivatives on precomputed
/// torus derivatives (what a mesh or any other derivative source pays).
template <class S>
void BM_KernelOnly(benchmark::State& state) {
  std::array<dgtex::SurfaceDerivatives<S>, kTable> derivs;
  const auto& uv = parameters<S>();
  for (int k = 0; k < kTable; ++k)
    derivs[k] = dgtex::Torus<S>{}.derivatives(uv[k](0), uv[k](1));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kTable - 1);
    benchmark::DoNotOptimize(dgtex::neighborhood_from_derivatives(derivs[k], uv[k]));
  }
  state.SetItemsProcessed(state.iterations());
}

/// The analytic torus derivatives alone (the trigonometry).
template <class S>
void BM_TorusDerivativesOnly(benchmark::State& state) {
  const auto& uv = parameters<S>();
  const dgtex::Torus<S> torus;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = uv[i++ & (kTable - 1)];
    benchmark::DoNotOptimize(torus.derivatives(p(0), p(1)));
  }
  state.SetItemsProcessed(state.iterations());
}

/// The batched API, neighborhoods(): the whole table per pass (block_size<S> points per
/// kernel call, the built-ins' sines and cosines vectorised), counted per point.
template <class S, class Surface>
void batched(benchmark::State& state, const Surface& surface) {
  const auto& uv = parameters<S>();
  static std::array<dgtex::Neighborhood<S>, kTable> out;
  for (auto _ : state) {
    dgtex::neighborhoods(surface, uv, std::span<dgtex::Neighborhood<S>>(out));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kTable);
}
template <class S>
void BM_SphereBatch(benchmark::State& s) {
  batched<S>(s, dgtex::Sphere<S>{});
}
template <class S>
void BM_TorusBatch(benchmark::State& s) {
  batched<S>(s, dgtex::Torus<S>{});
}
template <class S>
void BM_BezierBatch(benchmark::State& s) {
  batched<S>(s, dgtex::BezierPatch<S>::example());
}
template <class S>
void BM_TorusAutodiffBatch(benchmark::State& s) {
  const dgtex::Torus<S> torus;
  batched<S>(s, dgtex::make_surface([torus](auto u, auto v) { return torus.position(u, v); }));
}
/// The same callable through make_simd_surface(): nested AutoDiff on SIMD lanes.
template <class S>
void BM_TorusAutodiffSimdBatch(benchmark::State& s) {
  const dgtex::Torus<S> torus;
  batched<S>(s, dgtex::make_simd_surface([torus](auto u, auto v) { return torus.position(u, v); }));
}

}  // namespace

BENCHMARK_TEMPLATE(BM_SphereBatch, float);
BENCHMARK_TEMPLATE(BM_SphereBatch, double);
BENCHMARK_TEMPLATE(BM_TorusBatch, float);
BENCHMARK_TEMPLATE(BM_TorusBatch, double);
BENCHMARK_TEMPLATE(BM_BezierBatch, float);
BENCHMARK_TEMPLATE(BM_BezierBatch, double);
BENCHMARK_TEMPLATE(BM_TorusAutodiffBatch, float);
BENCHMARK_TEMPLATE(BM_TorusAutodiffBatch, double);
BENCHMARK_TEMPLATE(BM_TorusAutodiffSimdBatch, float);
BENCHMARK_TEMPLATE(BM_TorusAutodiffSimdBatch, double);
BENCHMARK_TEMPLATE(BM_KernelOnly, float);
BENCHMARK_TEMPLATE(BM_KernelOnly, double);
BENCHMARK_TEMPLATE(BM_TorusDerivativesOnly, float);
BENCHMARK_TEMPLATE(BM_TorusDerivativesOnly, double);
BENCHMARK_TEMPLATE(BM_Sphere, float);
BENCHMARK_TEMPLATE(BM_Sphere, double);
BENCHMARK_TEMPLATE(BM_Torus, float);
BENCHMARK_TEMPLATE(BM_Torus, double);
BENCHMARK_TEMPLATE(BM_Bezier, float);
BENCHMARK_TEMPLATE(BM_Bezier, double);
BENCHMARK_TEMPLATE(BM_TorusAutodiff, float);
BENCHMARK_TEMPLATE(BM_TorusAutodiff, double);
BENCHMARK_TEMPLATE(BM_ImplicitTorus, float);
BENCHMARK_TEMPLATE(BM_ImplicitTorus, double);
