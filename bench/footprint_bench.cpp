// ns per pixel for the §6 → §1 → §8 → §1.10 chain (issue: ≤ 20 ns scalar, float): the camera
// ray differentials, the neighbourhood at the hit, the slide onto the tangent plane, the
// Jacobian and the ellipse footprint. The hit parameters (u, v, t) are precomputed per pixel
// (intersection is the renderer's, not part of this chain).
#include <benchmark/benchmark.h>

#include <vector>

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/footprint.hpp"
#include "dgtex/footprint/pixel_footprints.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace {

using namespace dgtex;

struct ScreenHit {  // float ij, as the chain reads it
  Vec2<float> ij;
  float u, v;
};

/// The pixels of a 256×256 view whose ray hits the surface, with their (u, v).
template <class Surface>
std::vector<ScreenHit> hits(const Surface& surface, const Camera<double>& cam) {
  std::vector<ScreenHit> out;
  for (int row = 0; row < 256; row += 2)
    for (int col = 0; col < 256; col += 2) {
      const Vec2<double> ij = pixel_center<double>(col, row);
      const Ray<double> ray = ray_from_screen(cam, ij);
      // March to the first sign change of a coarse distance proxy, then Newton on (u, v, t).
      double best = 1e9, bu = 0, bv = 0, bt = 0;
      for (int a = 0; a < 64; ++a)
        for (int b = 0; b < 32; ++b) {
          const double u = (a + 0.5) / 64, v = (b + 0.5) / 32;
          const Vec3<double> p = surface.derivatives(u, v).position;
          const double t = (p - ray.origin).dot(ray.direction);
          const double d = (ray.origin + t * ray.direction - p).norm();
          if (d < best && t > 0) best = d, bu = u, bv = v, bt = t;
        }
      if (best > 0.3) continue;
      Vec3<double> uvt(bu, bv, bt);
      bool converged = false;
      for (int it = 0; it < 20 && !converged; ++it) {
        const auto d = surface.derivatives(uvt(0), uvt(1));
        const Vec3<double> f = d.position - (ray.origin + uvt(2) * ray.direction);
        Mat3<double> j;
        j << d.dpdu.transpose(), d.dpdv.transpose(), -ray.direction.transpose();
        uvt -= j.partialPivLu().solve(f.transpose()).transpose();
        converged = f.norm() < 1e-12;
      }
      if (converged) out.push_back({ij.cast<float>(), float(uvt(0)), float(uvt(1))});
    }
  return out;
}

Camera<double> view_of(const Vec3<double>& eye) {
  const auto v = look_at_view<double>(eye, Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
  return make_camera<double>(Mat4<double>::Identity(), *v,
                             perspective_projection<double>(0.9, 1, 0.1, 100),
                             screen_map<double>(256, 256), 256, 256);
}

template <class Surface>
void chain(benchmark::State& state, const Surface& surface, const std::vector<ScreenHit>& px,
           const Camera<float>& cam) {
  std::size_t i = 0;
  for (auto _ : state) {
    const ScreenHit& p = px[i++ % px.size()];
    const RayDifferentials<float> rd = camera_ray_differentials(cam, p.ij);  // §6
    const Neighborhood<float> nb = neighborhood(surface, p.u, p.v);          // §1
    const float t = (nb.position - rd.origin).dot(rd.direction);
    const Mat23<float> xh = slide_onto_surface(transfer(rd, t), rd.direction, nb.normal);  // §8
    const Footprint<float> f = make_footprint(jacobian_from_surface_differentials(xh, nb.tangents));
    benchmark::DoNotOptimize(f.ellipse());  // §1.10
  }
  state.SetItemsProcessed(state.iterations());
}

/// The benchmark's hits as the batched calls take them.
std::vector<dgtex::PixelHit<float>> pixel_hits(const std::vector<ScreenHit>& px) {
  std::vector<dgtex::PixelHit<float>> hits;
  for (const ScreenHit& p : px)
    hits.push_back({p.ij, Vec2<float>(p.u, p.v)});
  return hits;
}

/// The same chain through the batched API, pixel_footprints(): the camera's rays prepared
/// once (camera_rays(), outside the loop: once per image), block_size<float> pixels per
/// kernel call, counted per pixel.
template <class Surface>
void batched(benchmark::State& state, const Surface& surface, const std::vector<ScreenHit>& px,
             const Camera<float>& cam) {
  const std::vector<dgtex::PixelHit<float>> hits = pixel_hits(px);
  std::vector<PixelFootprint<float>> out(hits.size());
  const CameraRays<float> rays = camera_rays(cam);
  for (auto _ : state) {
    pixel_footprints(rays, surface, hits, std::span(out));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(hits.size()));
}

/// The batched chain with the whole neighbourhood too (curvature included, which the
/// footprint itself does not need): neighborhoods() then pixel_footprints() on the same hits.
template <class Surface>
void batched_with_neighborhoods(benchmark::State& state, const Surface& surface,
                                const std::vector<ScreenHit>& px, const Camera<float>& cam) {
  const std::vector<dgtex::PixelHit<float>> hits = pixel_hits(px);
  std::vector<Vec2<float>> uv;
  for (const auto& h : hits)
    uv.push_back(h.uv);
  std::vector<PixelFootprint<float>> out(hits.size());
  std::vector<Neighborhood<float>> nbs(hits.size());
  const CameraRays<float> rays = camera_rays(cam);
  for (auto _ : state) {
    neighborhoods(surface, uv, std::span(nbs));
    pixel_footprints(rays, surface, hits, std::span(out));
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(nbs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(hits.size()));
}

void BM_PixelNeighborhoodAndFootprintTorusBatch(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(6, 2, 4));
  static const auto px = hits(Torus<double>{2, 0.7}, cam);
  batched_with_neighborhoods(state, Torus<float>{2, 0.7f}, px,
                             make_camera<float>(cam.screen_from_world.cast<float>()));
}

/// One pixel per call through pixel_footprint() (the batch's arithmetic, one lane), with the
/// surface's one-point derivatives: what a renderer that shades pixel by pixel would call.
template <class Surface>
void one_pixel(benchmark::State& state, const Surface& surface, const std::vector<ScreenHit>& px,
               const Camera<float>& cam) {
  const CameraRays<float> rays = camera_rays(cam);
  std::size_t i = 0;
  for (auto _ : state) {
    const ScreenHit& p = px[i++ % px.size()];
    benchmark::DoNotOptimize(pixel_footprint(rays, surface.derivatives(p.u, p.v), p.ij));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PixelFootprintSphereOne(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(3, 1, 1.5));
  static const auto px = hits(Sphere<double>{1}, cam);
  one_pixel(state, Sphere<float>{1}, px, make_camera<float>(cam.screen_from_world.cast<float>()));
}

void BM_PixelFootprintTorusOne(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(6, 2, 4));
  static const auto px = hits(Torus<double>{2, 0.7}, cam);
  one_pixel(state, Torus<float>{2, 0.7f}, px,
            make_camera<float>(cam.screen_from_world.cast<float>()));
}

/// The same work through the one call that shares the derivatives between the two.
template <class Surface>
void batched_fused(benchmark::State& state, const Surface& surface,
                   const std::vector<ScreenHit>& px, const Camera<float>& cam) {
  const std::vector<dgtex::PixelHit<float>> hits = pixel_hits(px);
  std::vector<PixelFootprint<float>> out(hits.size());
  std::vector<Neighborhood<float>> nbs(hits.size());
  const CameraRays<float> rays = camera_rays(cam);
  for (auto _ : state) {
    pixel_footprints(rays, surface, hits, std::span(out), std::span(nbs));
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(nbs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(hits.size()));
}

void BM_PixelFootprintWithNeighborhoodTorusBatch(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(6, 2, 4));
  static const auto px = hits(Torus<double>{2, 0.7}, cam);
  batched_fused(state, Torus<float>{2, 0.7f}, px,
                make_camera<float>(cam.screen_from_world.cast<float>()));
}

void BM_PixelFootprintSphereBatch(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(3, 1, 1.5));
  static const auto px = hits(Sphere<double>{1}, cam);
  batched(state, Sphere<float>{1}, px, make_camera<float>(cam.screen_from_world.cast<float>()));
}

void BM_PixelFootprintTorusBatch(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(6, 2, 4));
  static const auto px = hits(Torus<double>{2, 0.7}, cam);
  batched(state, Torus<float>{2, 0.7f}, px,
          make_camera<float>(cam.screen_from_world.cast<float>()));
}

void BM_PixelFootprintSphere(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(3, 1, 1.5));
  static const auto px = hits(Sphere<double>{1}, cam);
  chain(state, Sphere<float>{1}, px, make_camera<float>(cam.screen_from_world.cast<float>()));
}

void BM_PixelFootprintTorus(benchmark::State& state) {
  const Camera<double> cam = view_of(Vec3<double>(6, 2, 4));
  static const auto px = hits(Torus<double>{2, 0.7}, cam);
  chain(state, Torus<float>{2, 0.7f}, px, make_camera<float>(cam.screen_from_world.cast<float>()));
}

}  // namespace

BENCHMARK(BM_PixelFootprintSphere);
BENCHMARK(BM_PixelFootprintTorus);
BENCHMARK(BM_PixelFootprintSphereOne);
BENCHMARK(BM_PixelFootprintTorusOne);
BENCHMARK(BM_PixelFootprintSphereBatch);
BENCHMARK(BM_PixelFootprintTorusBatch);
BENCHMARK(BM_PixelNeighborhoodAndFootprintTorusBatch);
BENCHMARK(BM_PixelFootprintWithNeighborhoodTorusBatch);
