// The fast path for a renderer that can work on many pixels at once: the footprints of a whole
// image's hits in one call (SIMD across pixels), then the texture lookups in one call.
//
//   1. camera_rays(camera): the camera's ray family, prepared once per image (§5, §6);
//   2. your renderer finds, per pixel, the (u, v) where its ray meets the surface;
//   3. pixel_footprints(rays, surface, hits, out): J = ∂(u,v)/∂(i,j) and the footprint ellipse
//      of every hit (§6 → §8 → §1.10), block_size<float> = 16 pixels at a time;
//   4. Texture::sample(lookups, out, options): the lookups, trilinear here (batched: 16 at a
//      time, their cache misses overlapped).
// A checkered sphere in float, written to a PNG. The program checks that the batched calls
// give what the one-pixel calls give (pixel_footprint(), the one-lookup sample()), and prints
// how many pixels per second each route managed on this machine (a measurement, not a check).
//
// Usage: batched_footprints [output directory, default "."]
#include <dgtex/camera/camera.hpp>
#include <dgtex/footprint/pixel_footprints.hpp>
#include <dgtex/geometry/parametric_surfaces.hpp>
#include <dgtex/texture/texture.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

using namespace dgtex;

namespace {

constexpr int kSize = 384;

/// Your renderer's ray–sphere test (unit sphere at the origin) and the sphere's (u, v) at the
/// hit, in dgtex's Sphere parametrization: φ = 2πu, θ = π(v − ½).
std::optional<Vec2<double>> hit_sphere(const Vec3<double>& o, const Vec3<double>& d) {
  const double b = o.dot(d), c = o.squaredNorm() - 1, disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const Vec3<double> x = o + (-b - std::sqrt(disc)) * d;
  double u = std::atan2(x(1), x(0)) / (2 * std::numbers::pi);
  if (u < 0) u += 1;
  return Vec2<double>(u, std::asin(std::clamp(x(2), -1.0, 1.0)) / std::numbers::pi + 0.5);
}

Image checker_texture() {
  const int n = 1024, square = 32;  // 32 × 32 squares over the sphere
  Image img = make_image(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float c = float(((x / square) + (y / square)) % 2);
      img.at(x, y, 0) = c;
      img.at(x, y, 1) = 0.4f + 0.6f * c;
      img.at(x, y, 2) = 1 - 0.8f * c;
    }
  return img;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const std::optional<Mat4<double>> view = look_at_view<double>({3, 1, 1.5}, {0, 0, 0}, {0, 0, 1});
  const Mat4<double> a =
      *view * perspective_projection<double>(0.6, 1, 0.1, 100) * screen_map<double>(kSize, kSize);
  const Camera<double> cam = make_camera<double>(a, kSize, kSize);
  const Camera<float> camf = make_camera<float>(a.cast<float>(), kSize, kSize);

  // 2. The hits: which pixels see the sphere, and where. (Intersection is the renderer's.)
  std::vector<PixelHit<float>> hits;
  for (int row = 0; row < kSize; ++row)
    for (int col = 0; col < kSize; ++col) {
      const Ray<double> ray = ray_from_screen(cam, pixel_center<double>(col, row));
      if (!ray.valid()) continue;
      if (const auto uv = hit_sphere(ray.origin, ray.direction))
        hits.push_back({pixel_center<float>(col, row), uv->cast<float>()});
    }

  // 1 and 3. The rays once, then every hit's footprint in one call.
  const CameraRays<float> rays = camera_rays(camf);
  const Sphere<float> sphere{1};
  std::vector<PixelFootprint<float>> footprints(hits.size());
  auto t0 = std::chrono::steady_clock::now();
  pixel_footprints(rays, sphere, std::span<const PixelHit<float>>(hits),
                   std::span<PixelFootprint<float>>(footprints));
  const double batched_footprint_s = seconds_since(t0);

  // 4. The lookups in one call.
  const Texture texture(checker_texture(), Wrap::repeat);
  FilterOptions options;
  options.filter = Filter::trilinear;
  std::vector<TextureLookup> lookups(hits.size());
  for (std::size_t k = 0; k < hits.size(); ++k)
    lookups[k] = {hits[k].uv, footprints[k].footprint.jacobian()};
  std::vector<TextureSample> samples(hits.size());
  t0 = std::chrono::steady_clock::now();
  texture.sample(std::span<const TextureLookup>(lookups), std::span<TextureSample>(samples),
                 options);
  const double batched_lookup_s = seconds_since(t0);

  // The same one pixel at a time, for the check and the comparison.
  std::size_t differ = 0, invalid = 0;
  t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const PixelFootprint<float> one =
        pixel_footprint(rays, sphere.derivatives(hits[k].uv(0), hits[k].uv(1)), hits[k].ij);
    const TextureSample s = texture.sample(hits[k].uv, one.footprint.jacobian(), options);
    invalid += !one.valid();
    // Equal to float rounding, not bit for bit: the batch evaluates the sphere's sines and
    // cosines 16 at a time (a vectorised polynomial) and the LOD's log2 likewise; towards the
    // limb J amplifies those last-bit differences (by 1/cos of the ray's incidence: 1.7e-5
    // at most here).
    const Mat2<float>& jb = footprints[k].footprint.duv_dij;
    if (one.footprint.status != footprints[k].footprint.status ||
        (one.footprint.duv_dij - jb).norm() > 1e-4f * jb.norm() ||
        ((s.value - samples[k].value).abs() > 1e-4f).any())
      ++differ;
  }
  const double one_s = seconds_since(t0);

  Image img = make_image(kSize, kSize, 3);
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const int col = int(hits[k].ij(0)), row = int(hits[k].ij(1));
    for (int c = 0; c < 3; ++c)
      img.at(col, row, c) = samples[k].value(c);
  }
  const std::string path = dir + "/batched_footprints.png";
  const std::string error = save_image(img, path);

  const double n = double(hits.size());
  std::printf("%zu pixels hit the sphere (%zu without a footprint: the fallback says why)\n",
              hits.size(), invalid);
  std::printf(
      "batched: footprints %.1f ns/pixel, trilinear lookups %.1f ns/pixel; "
      "one pixel at a time: %.1f ns/pixel for both\n",
      1e9 * batched_footprint_s / n, 1e9 * batched_lookup_s / n, 1e9 * one_s / n);
  std::printf("%s %s\n", error.empty() ? "wrote" : "could not write", path.c_str());
  if (differ)
    std::printf("FAILED: %zu pixels differ between the batched and one-pixel calls\n", differ);
  return differ == 0 && error.empty() && hits.size() > 10000 ? 0 : 1;
}
