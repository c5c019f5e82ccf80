// Anti-aliased texturing in your own ray tracer, with dgtex doing only the differential part.
//
// The ray casting here is the program's own (two triangles of ground, one mirror ball, a
// Möller–Trumbore and a quadratic): that is the part a renderer already has. dgtex supplies,
// per pixel,
//   1. the camera ray and its differentials (§6):  camera_ray_differentials(),
//   2. the triangle's texture tangents x_u, x_v (§2): face_tangents(),
//   3. J = ∂(u,v)/∂(i,j) by sliding the differentials onto the hit's tangent plane (§8):
//      jacobian_at_hit(); seen in the mirror, the same through one reflection (§12.1):
//      specular_footprint(); and the footprint it defines, make_footprint(),
//   4. the texture lookup filtered over that footprint: Texture::sample().
// It renders the scene twice, with bilinear lookups (no footprint: aliasing) and with EWA, to
// one PNG side by side, and checks what the footprint buys: where a pixel's footprint spans several
// checker squares in every direction, its right value is the checker's mean (½); EWA must be close
// to it there, bilinear is not.
//
// Usage: filter_your_hits [output directory, default "."]
#include <dgtex/camera/camera.hpp>
#include <dgtex/camera/wavefront.hpp>
#include <dgtex/footprint/footprint.hpp>
#include <dgtex/footprint/ray_jacobian.hpp>
#include <dgtex/geometry/neighborhood.hpp>
#include <dgtex/geometry/parametric_surfaces.hpp>
#include <dgtex/math/norms.hpp>
#include <dgtex/mesh/tangents.hpp>
#include <dgtex/texture/texture.hpp>
#include <dgtex/wavefront/interface.hpp>
#include <dgtex/wavefront/specular_footprint.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>
#include <string>

using namespace dgtex;

namespace {

constexpr int kWidth = 480, kHeight = 270;
constexpr int kSquaresPerTile = 8;        // checker squares along one texture repeat
constexpr double kWorldPerTile = 4;       // world units per texture repeat on the ground
const Vec3<double> kBall(1.8, 1.5, 1.0);  // the mirror ball's centre; radius 1
constexpr double kBallRadius = 1;

/// The ground: a 4000 × 4000 square at z = 0 as two triangles, u = x/4, v = y/4 (far enough
/// that its far rows are minified in every direction).
struct Triangle {
  Vec3<double> p[3];
  Vec2<double> uv[3];
};
Triangle ground(int which) {
  const double s = 2000;
  const Vec3<double> c[4] = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
  const int k[2][3] = {{0, 1, 2}, {0, 2, 3}};
  Triangle t;
  for (int i = 0; i < 3; ++i) {
    t.p[i] = c[k[which][i]];
    t.uv[i] = t.p[i].head<2>() / kWorldPerTile;
  }
  return t;
}

struct GroundHit {
  double t;
  Vec3<double> position;
  Vec2<double> uv;
  int triangle;
};

/// Your renderer's ray–triangle test (Möller–Trumbore), nearest hit of the two triangles.
std::optional<GroundHit> hit_ground(const Vec3<double>& o, const Vec3<double>& d) {
  std::optional<GroundHit> best;
  for (int k = 0; k < 2; ++k) {
    const Triangle tri = ground(k);
    const Vec3<double> e1 = tri.p[1] - tri.p[0], e2 = tri.p[2] - tri.p[0];
    const Vec3<double> q = d.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-12) continue;
    const Vec3<double> s = o - tri.p[0];
    const double b1 = s.dot(q) / det, b2 = d.dot(s.cross(e1)) / det;
    const double t = e2.dot(s.cross(e1)) / det;
    if (b1 < 0 || b2 < 0 || b1 + b2 > 1 || t <= 1e-9 || (best && t >= best->t)) continue;
    best = GroundHit{t, o + t * d, (1 - b1 - b2) * tri.uv[0] + b1 * tri.uv[1] + b2 * tri.uv[2], k};
  }
  return best;
}

/// Your renderer's ray–sphere test: the nearer positive root.
std::optional<double> hit_ball(const Vec3<double>& o, const Vec3<double>& d) {
  const Vec3<double> oc = o - kBall;
  const double b = oc.dot(d), c = oc.squaredNorm() - kBallRadius * kBallRadius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  return t > 1e-9 ? std::optional<double>(t) : std::nullopt;
}

/// The flat ground's neighbourhood at a hit: position, the triangle's tangents, no curvature.
Neighborhood<double> ground_neighborhood(const GroundHit& h) {
  const Triangle tri = ground(h.triangle);
  SurfaceDerivatives<double> d;
  d.position = h.position;
  const FaceTangents ft = face_tangents(tri.p, tri.uv);  // §2: x_u, x_v from the UVs
  d.dpdu = ft.dpduv.row(0);
  d.dpdv = ft.dpduv.row(1);
  return neighborhood_from_derivatives(d, h.uv);
}

/// The ball's neighbourhood at a hit: dgtex's sphere at the hit's (u, v), moved to the centre.
Neighborhood<double> ball_neighborhood(const Vec3<double>& x) {
  const Vec3<double> p = (x - kBall) / kBallRadius;
  double u = std::atan2(p(1), p(0)) / (2 * std::numbers::pi);
  if (u < 0) u += 1;
  const double v = std::asin(std::clamp(p(2), -1.0, 1.0)) / std::numbers::pi + 0.5;
  Neighborhood<double> nb = neighborhood(Sphere<double>{kBallRadius}, u, v);
  nb.position += kBall;
  return nb;
}

Image checker_texture() {
  const int n = 512, square = n / kSquaresPerTile;
  Image img = make_image(n, n, 1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      img.at(x, y, 0) = float(((x / square) + (y / square)) % 2);
  return img;
}

struct Check {
  double squared_error = 0;  // against ½, over the far-field pixels
  int pixels = 0;
  double rms() const { return pixels ? std::sqrt(squared_error / pixels) : 0; }
};

struct Rendered {
  Image image;
  Check check;
};

/// Renders the scene with `options`, and checks the far field.
Rendered render(const Camera<double>& cam, const Texture& texture, const FilterOptions& options) {
  Image img = make_image(kWidth, kHeight, 3);
  Check check;
  const float sky[3] = {0.55f, 0.7f, 0.95f};
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 0; col < kWidth; ++col) {
      // 1. The camera ray through the pixel centre and its differentials (§6).
      const RayDifferentials<double> ray =
          camera_ray_differentials(cam, pixel_center<double>(col, row));
      float value = -1;  // -1: sky
      float tint = 1;
      if (!ray.valid()) continue;  // (a perspective camera's rays always are; ray.status says why)
      const std::optional<GroundHit> g = hit_ground(ray.origin, ray.direction);
      const std::optional<double> b = hit_ball(ray.origin, ray.direction);
      if (b && (!g || *b < g->t)) {
        // The mirror: reflect, find the ground along the reflected ray, and carry the ray
        // differentials through the reflection to it (§12.1).
        const Neighborhood<double> ball = ball_neighborhood(ray.origin + *b * ray.direction);
        const Interface<double> mirror = facing_interface(ball, ray.direction);
        const Vec3<double> r = reflect_direction(ray.direction, mirror.normal);
        if (const std::optional<GroundHit> g2 = hit_ground(mirror.position, r)) {
          SpecularEvent<double> event;
          event.hit = ball;
          event.kind = SpecularEvent<double>::Kind::reflection;
          const TextureJacobian<double> j = specular_footprint(
              ray, std::span<const SpecularEvent<double>>(&event, 1), ground_neighborhood(*g2));
          value = texture.sample(g2->uv.cast<float>(), make_footprint(j.cast<float>()), options)
                      .value(0);
        }
        tint = 0.85f;
      } else if (g) {
        // 2–3. The hit's tangents, the differentials carried to the hit and slid onto its
        // tangent plane (§8), and J = ∂(u,v)/∂(i,j) (edge_on if the ray grazes the ground).
        const Neighborhood<double> nb = ground_neighborhood(*g);
        const TextureJacobian<double> j = jacobian_at_hit(ray, nb.position, nb.normal, nb.tangents);
        // 4. The lookup over the footprint.
        value =
            texture.sample(g->uv.cast<float>(), make_footprint(j.cast<float>()), options).value(0);
        // Far field: the footprint's minor axis spans ≥ 3 checker squares, so any box-like
        // pixel filter averages many squares and the right value is ½.
        if (j.valid() && sigma2(j.duv_dij) * kSquaresPerTile >= 3) {
          check.squared_error += (value - 0.5) * (value - 0.5);
          ++check.pixels;
        }
      }
      for (int c = 0; c < 3; ++c)
        img.at(col, row, c) = value < 0 ? sky[c] : tint * value;
    }
  }
  return {img, check};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const std::optional<Mat4<double>> view =
      look_at_view<double>({0, -6, 1.6}, {0, 10, -1.2}, {0, 0, 1});
  const Camera<double> cam = make_camera<double>(
      *view * perspective_projection<double>(0.9, double(kWidth) / kHeight, 0.1, 1e4) *
          screen_map<double>(kWidth, kHeight),
      kWidth, kHeight);
  const Texture texture(checker_texture(), Wrap::repeat);

  FilterOptions bilinear;
  bilinear.filter = Filter::bilinear;
  const FilterOptions ewa;  // the defaults: EWA over the footprint's ellipse
  const Rendered b = render(cam, texture, bilinear), e = render(cam, texture, ewa);
  std::printf("far field (%d pixels): RMS error against the mean, bilinear %.3f, EWA %.3f\n",
              e.check.pixels, b.check.rms(), e.check.rms());

  // The two side by side, bilinear on the left.
  Image both = make_image(2 * kWidth + 8, kHeight, 3);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < both.width; ++x)
      for (int c = 0; c < 3; ++c)
        both.at(x, y, c) = x < kWidth        ? b.image.at(x, y, c)
                           : x >= kWidth + 8 ? e.image.at(x - kWidth - 8, y, c)
                                             : 1.0f;
  const std::string path = dir + "/filter_your_hits.png";
  const std::string error = save_image(both, path);
  if (error.empty())
    std::printf("wrote %s (bilinear | EWA)\n", path.c_str());
  else
    std::printf("FAILED: %s\n", error.c_str());
  // Bilinear reads one point of a black-and-white checker: ~0.5 error. EWA averages the
  // footprint: it must be several times closer.
  const bool ok =
      error.empty() && e.check.pixels > 200 && b.check.rms() > 0.3 && e.check.rms() < 0.1;
  if (!ok) std::printf("FAILED: the footprint-filtered far field is not close to the mean\n");
  return ok ? 0 : 1;
}
