#include "dgtex/render/renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "dgtex/camera/camera.hpp"
#include "integrator.hpp"

namespace dgtex::render {

namespace {

constexpr int tile = 16;

using detail::hash32;
using detail::unit_interval;

Camera<double> make_scene_camera(const CameraDesc& c) {
  // (The parser has checked the look-at frame and the size.)
  return c.projection == CameraDesc::Projection::perspective
             ? *look_at_perspective(c.eye, c.target, c.up, c.fov_y_degrees * std::numbers::pi / 180,
                                    c.width, c.height)
             : *look_at_orthographic(c.eye, c.target, c.up, c.ortho_height, c.width, c.height);
}

/// Whether a filter reads the footprint (the ray differentials) rather than a point.
bool reads_footprint(Filter f) {
  return f != Filter::nearest && f != Filter::bilinear;
}

/// Whether any lookup in the scene is filtered by its footprint: a texture, bump or normal map
/// under a footprint filter, a solid texture (always box-filtered over its footprint), the
/// environment, or a glossy highlight under specular anti-aliasing.
bool filters_by_footprint(const Scene& scene) {
  // The environment's lookups (background, mirrors, glass) under a footprint filter.
  if (scene.environment && reads_footprint(scene.render.filter.filter)) return true;
  for (const MaterialDesc& m : scene.materials) {
    // Specular anti-aliasing widens a glossy highlight over the sample's footprint.
    if (m.kind == MaterialDesc::Kind::glossy && scene.render.specular_aa) return true;
    const bool looks_up = m.texture >= 0 || m.bump >= 0 || m.normal_map >= 0;
    if (m.mapping == Mapping::solid ||
        (looks_up && reads_footprint(m.filter.value_or(scene.render.filter).filter)))
      return true;
  }
  // A mesh's file textures take the filter of the object's material.
  for (const ObjectDesc& o : scene.objects)
    if (o.file_materials && o.material >= 0 &&
        reads_footprint(
            scene.materials[std::size_t(o.material)].filter.value_or(scene.render.filter).filter))
      return true;
  return false;
}

}  // namespace

int max_threads() {
  return 16 * std::max(1, int(std::thread::hardware_concurrency()));
}

Frame render_frame(const World& world, const RenderSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const Scene& scene = world.scene();
  const int w = scene.camera.width, h = scene.camera.height;
  const Camera<double> camera = make_scene_camera(scene.camera);
  const detail::Integrator tracer(world, camera);
  const int n = int(std::ceil(std::sqrt(double(scene.render.spp)) - 1e-9));
  // With n > 1 each sample carries its own sub-pixel's footprint. A footprint-filtered lookup
  // already integrates over that sub-pixel, so its sample sits at the sub-pixel's centre (as
  // rendering at n× the resolution and box-downsampling): jittering it as well would add point-
  // sampling noise to a pre-filtered value, and supersampling would then converge more slowly
  // than one sample. Point-sampled scenes (nearest, bilinear, untextured) are jittered
  // within each stratum, which trades the regular grid's aliasing for noise.
  const bool jitter = n > 1 && !filters_by_footprint(scene);
  Frame frame;
  frame.color = make_image(w, h, 3);
  std::vector<std::string> channels;
  for (const Aov a : settings.aovs)
    for (const std::string& c : aov_channels(a))
      channels.push_back(c);
  if (!channels.empty()) {
    // Any number of channels (make_image is for textures, 1–4).
    frame.aovs = Image{w, h, int(channels.size()),
                       std::vector<float>(std::size_t(w) * h * channels.size()), channels};
  }
  const std::array<int, 4> window = settings.window.value_or(std::array<int, 4>{0, 0, w, h});
  const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
  std::atomic<int> done{0}, shown{-1};
  std::mutex report;
  bool reported = false;
  const auto render_tile = [&](int index) {
    const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
    for (int y = std::max(y0, window[1]); y < std::min({y0 + tile, h, window[3]}); ++y)
      for (int x = std::max(x0, window[0]); x < std::min({x0 + tile, w, window[2]}); ++x) {
        Color sum = Color::Zero();
        detail::PathAov aov;
        detail::PathAov* want = channels.empty() ? nullptr : &aov;
        for (int s = 0; s < n * n; ++s) {
          Vec2<double> ij = pixel_center<double>(x, y);
          if (n > 1 && !jitter) {
            ij = Vec2<double>(x + (s % n + 0.5) / n, y + (s / n + 0.5) / n);
          } else if (n > 1) {
            const std::uint32_t seed =
                hash32(std::uint32_t(y * w + x) * 0x9e3779b9U + std::uint32_t(s));
            ij = Vec2<double>(x + (s % n + unit_interval(seed)) / n,
                              y + (s / n + unit_interval(hash32(seed))) / n);
          }
          const detail::PathRay ray = tracer.camera_ray(ij, n);
          // The sample's own random numbers (environment light, glossy BRDF): a stream keyed
          // by pixel and sample, apart from the jitter's.
          detail::Sampler rng(hash32(
              hash32(std::uint32_t(y * w + x) * 0x9e3779b9U + std::uint32_t(s)) ^ 0x68bc21ebU));
          sum += ray.ray.valid() ? tracer.radiance(ray, 0, 1, rng, n == 1 ? want : nullptr)
                                 : scene.render.background;
        }
        if (want && n > 1) {
          const detail::PathRay centre = tracer.camera_ray(pixel_center<double>(x, y), 1);
          detail::Sampler rng(hash32(std::uint32_t(y * w + x) ^ 0x2545f491U));
          if (centre.ray.valid()) tracer.radiance(centre, 0, 1, rng, want);
        }
        const Color c = sum / double(n * n);
        for (int k = 0; k < 3; ++k)
          frame.color.at(x, y, k) = float(c(k));
        if (want)
          detail::write_aov(aov, settings.aovs,
                            &frame.aovs.texels[(std::size_t(y) * w + x) * channels.size()]);
      }
    const int finished = ++done;
    if (!settings.progress) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int percent = 100 * finished / (tiles_x * tiles_y);
    if (elapsed < 1 || percent <= shown.load() || !report.try_lock()) return;
    if (percent > shown.load()) {  // once per percent
      shown = percent;
      std::fprintf(stderr, "\rdgtex render: %3d%%", percent);
      reported = true;
    }
    report.unlock();
  };
  tbb::task_arena arena(settings.threads > 0 ? std::min(settings.threads, max_threads())
                                             : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int i = r.begin(); i != r.end(); ++i)
                          render_tile(i);
                      });
  });
  frame.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (reported) std::fprintf(stderr, "\rdgtex render: 100%% (%.1f s)\n", frame.seconds);
  return frame;
}

}  // namespace dgtex::render
