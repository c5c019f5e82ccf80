// ns per specular event (both representations) and per pixel for a 2-event (glass in/out)
// specular footprint, float. Hits are precomputed: intersection is the renderer's.
#include <benchmark/benchmark.h>

#include <vector>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/wavefront/specular_footprint.hpp"
#include "dgtex/wavefront/wavefront_tracing.hpp"

namespace {

using namespace dgtex;

struct EventCase {
  RayDifferentials<float> ray;  ///< at the hit
  Wavefront<float> wave;        ///< at the hit
  Interface<float> surface;
};

std::vector<EventCase> event_cases() {
  std::vector<EventCase> out;
  const Torus<float> torus{2, 0.7f};
  for (int k = 0; k < 256; ++k) {
    const float u = (k % 16 + 0.5f) / 16, v = (k / 16 + 0.5f) / 16;
    const Neighborhood<float> nb = neighborhood(torus, u, v);
    EventCase c;
    c.ray.origin = nb.position;
    c.ray.direction = (-nb.normal + 0.3f * nb.tangents.row(0).normalized()).normalized();
    c.ray.dorigin_dij << 0.01f, 0.002f, 0, -0.001f, 0.012f, 0.003f;
    c.ray.ddirection_dij << -0.004f, 0.001f, 0.0005f, 0.0007f, -0.003f, 0.001f;
    c.ray.status = Status::ok;
    c.wave = wavefront_from_differentials(c.ray);
    c.surface = facing_interface(nb, c.ray.direction);
    out.push_back(c);
  }
  return out;
}

void BM_ReflectRayDifferentials(benchmark::State& state) {
  const auto cases = event_cases();
  std::size_t i = 0;
  for (auto _ : state) {
    const EventCase& c = cases[i++ & 255];
    benchmark::DoNotOptimize(reflect(c.ray, c.surface));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RefractRayDifferentials(benchmark::State& state) {
  const auto cases = event_cases();
  std::size_t i = 0;
  for (auto _ : state) {
    const EventCase& c = cases[i++ & 255];
    benchmark::DoNotOptimize(refract(c.ray, c.surface, 1.0f, 1.5f));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ReflectWavefront(benchmark::State& state) {
  const auto cases = event_cases();
  std::size_t i = 0;
  for (auto _ : state) {
    const EventCase& c = cases[i++ & 255];
    benchmark::DoNotOptimize(reflect(c.wave, c.surface));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RefractWavefront(benchmark::State& state) {
  const auto cases = event_cases();
  std::size_t i = 0;
  for (auto _ : state) {
    const EventCase& c = cases[i++ & 255];
    benchmark::DoNotOptimize(refract(c.wave, c.surface, 1.0f, 1.5f));
  }
  state.SetItemsProcessed(state.iterations());
}

/// Camera ray differentials → glass sphere in → out → environment sphere: J, per pixel. The
/// neighbourhoods of the three hits are computed in the loop (as a renderer would).
void BM_TwoEventSpecularFootprint(benchmark::State& state) {
  const auto view =
      look_at_view<float>(Vec3<float>(0, -4, 1), Vec3<float>(0, 0, 0), Vec3<float>(0, 0, 1));
  const Camera<float> cam = make_camera<float>(Mat4<float>::Identity(), *view,
                                               perspective_projection<float>(0.8f, 1, 0.1f, 100),
                                               screen_map<float>(256, 256), 256, 256);
  const Sphere<float> glass{1}, env{10};
  // A fixed path near the image centre (hit parameters precomputed by hand for this view).
  const Vec2<float> ij(128.5f, 140.5f);
  const RayDifferentials<float> r = camera_ray_differentials(cam, ij);
  auto sphere_uv = [](const Vec3<float>& p) {
    float u = std::atan2(p(1), p(0)) / (2 * 3.14159265f);
    if (u < 0) u += 1;
    return Vec2<float>(u, std::asin(p(2) / p.norm()) / 3.14159265f + 0.5f);
  };
  auto hit = [](const Vec3<float>& o, const Vec3<float>& d, float radius) {
    const float b = o.dot(d), c = o.squaredNorm() - radius * radius;
    const float s = std::sqrt(b * b - c);
    return -b - s > 1e-4f ? -b - s : -b + s;
  };
  // Precompute the path's hit points once.
  Vec3<float> o = r.origin, d = r.direction;
  std::array<Vec3<float>, 3> points;
  for (int k = 0; k < 2; ++k) {
    o = o + hit(o, d, 1) * d;
    points[k] = o;
    const Vec3<float> n = (k == 0 ? o : Vec3<float>(-o)).normalized();
    d = refract_direction(d, n, k == 0 ? 1.0f : 1.5f, k == 0 ? 1.5f : 1.0f).direction;
  }
  points[2] = o + hit(o, d, 10) * d;
  for (auto _ : state) {
    std::array<SpecularEvent<float>, 2> events;
    for (int k = 0; k < 2; ++k) {
      const Vec2<float> uv = sphere_uv(points[k]);
      events[k].hit = neighborhood(glass, uv(0), uv(1));
      events[k].hit.position = points[k];
      events[k].kind = SpecularEvent<float>::Kind::refraction;
      events[k].eta_i = k == 0 ? 1.0f : 1.5f;
      events[k].eta_t = k == 0 ? 1.5f : 1.0f;
    }
    const Vec2<float> tuv = sphere_uv(points[2]);
    Neighborhood<float> target = neighborhood(env, tuv(0), tuv(1));
    target.position = points[2];
    benchmark::DoNotOptimize(specular_footprint<float>(r, std::span(events), target));
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_ReflectRayDifferentials);
BENCHMARK(BM_RefractRayDifferentials);
BENCHMARK(BM_ReflectWavefront);
BENCHMARK(BM_RefractWavefront);
BENCHMARK(BM_TwoEventSpecularFootprint);
