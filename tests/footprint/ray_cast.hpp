// Test support: seeded random cameras looking at a surface point, and the arbiter of every
// screen Jacobian — (u,v) recovered by actually casting the §5 ray through a screen point and
// intersecting the real surface (Newton on p(u,v) = o + t d), differenced across pixels.
#pragma once

#include <Eigen/LU>
#include <optional>

#include "dgtex/camera/ray.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "support/finite_differences.hpp"

namespace dgtex::test {

enum class CameraKind { perspective, orthographic, oblique };

inline const char* name(CameraKind k) {
  return k == CameraKind::perspective    ? "perspective"
         : k == CameraKind::orthographic ? "orthographic"
                                         : "oblique";
}

/// Every camera kind, for tests that run each.
constexpr CameraKind kKinds[] = {CameraKind::perspective, CameraKind::orthographic,
                                 CameraKind::oblique};

constexpr int kWidth = 640, kHeight = 480;

/// A camera of `kind` whose eye sees world point x (normal n) from within 65° of n, from
/// distance 2..6, with x off the image centre. nullopt if the draw is unusable (retry).
inline std::optional<Camera<double>> random_camera(std::mt19937_64& g, CameraKind kind,
                                                   const Vec3<double>& x, const Vec3<double>& n) {
  Vec3<double> dir;
  do {
    dir = uniform_vector<3>(g, -1, 1);
  } while (dir.norm() > 1 || dir.norm() < 0.1);
  dir = (n + 0.9 * dir.normalized()).normalized();  // within ~65° of n
  const Vec3<double> eye = x + uniform(g, 2, 6) * dir;
  const Vec3<double> target = x + 0.4 * uniform_vector<3>(g, -1, 1);
  const Vec3<double> up = uniform_vector<3>(g, -1, 1);
  const auto view = look_at_view<double>(eye, target, up);
  if (!view) return std::nullopt;
  Mat4<double> proj;
  const double aspect = double(kWidth) / kHeight;
  if (kind == CameraKind::perspective) {
    proj = perspective_projection<double>(uniform(g, 0.5, 1.6), aspect, 0.1, 100);
  } else {
    const double w = uniform(g, 2, 8);
    proj = orthographic_projection<double>(w, w / aspect, 0.1, 100);
    if (kind == CameraKind::oblique) {
      const Vec2<double> shear = uniform_vector<2>(g, -0.5, 0.5);
      proj = oblique(proj, shear(0), shear(1));
    }
  }
  const Mat4<double> a = *view * proj * screen_map<double>(kWidth, kHeight);
  const Camera<double> cam = make_camera<double>(a, kWidth, kHeight);
  if (!cam.valid()) return std::nullopt;
  return cam;
}

/// Intersects the ray with `surface` near (u0, v0) by Newton on (u, v, t); nullopt if it does
/// not converge.
template <class Surface>
std::optional<Vec3<double>> intersect(const Surface& surface, const Ray<double>& ray,
                                      Vec3<double> uvt) {
  for (int it = 0; it < 30; ++it) {
    const auto d = surface.derivatives(uvt(0), uvt(1));
    const Vec3<double> f = d.position - (ray.origin + uvt(2) * ray.direction);
    if (f.norm() < 1e-15 * (1 + d.position.norm())) return uvt;
    Mat3<double> j;  // columns: ∂f/∂u, ∂f/∂v, ∂f/∂t
    j << d.dpdu.transpose(), d.dpdv.transpose(), -ray.direction.transpose();
    uvt -= (j.partialPivLu().solve(f.transpose())).transpose();
  }
  const auto d = surface.derivatives(uvt(0), uvt(1));
  if ((d.position - (ray.origin + uvt(2) * ray.direction)).norm() < 1e-11) return uvt;
  return std::nullopt;
}

/// (u, v, t) of the ray cast through screen point ij, starting Newton from uvt0.
template <class Surface>
std::optional<Vec3<double>> cast(const Camera<double>& cam, const Surface& surface, Vec2<double> ij,
                                 const Vec3<double>& uvt0) {
  const Ray<double> ray = ray_from_screen(cam, ij);
  if (!ray.valid()) return std::nullopt;
  return intersect(surface, ray, uvt0);
}

/// The arbiter: J_fd = ∂(u,v)/∂(i,j) by Richardson central differences of ray-cast (u,v),
/// h = 1e-2 pixel. nullopt if any cast fails.
template <class Surface>
std::optional<Mat2<double>> ray_cast_jacobian(const Camera<double>& cam, const Surface& surface,
                                              Vec2<double> ij, const Vec3<double>& uvt0) {
  bool ok = true;
  auto uv = [&](double di, double dj) {
    const auto hit = cast(cam, surface, Vec2<double>(ij(0) + di, ij(1) + dj), uvt0);
    ok = ok && hit.has_value();
    return hit ? Vec2<double>(hit->template head<2>()) : Vec2<double>(0, 0);
  };
  Mat2<double> j;
  j << derivative([&](double t) { return uv(t, 0); }, 1e-2),
      derivative([&](double t) { return uv(0, t); }, 1e-2);
  if (!ok) return std::nullopt;
  return j;
}

/// A camera looking at a surface point, with the arbiter's Jacobian at that point's pixel.
struct View {
  Camera<double> camera;
  Neighborhood<double> nb;
  Vec2<double> ij;
  double t;  ///< distance from the ray origin to the hit
  Mat2<double> jfd;
};

/// One visible, non-grazing view of a random point of `surface` (u ∈ [0,1], v ∈ [v_lo, v_hi])
/// under a random camera of `kind`; nullopt if this draw is unusable (retry).
template <class Surface>
std::optional<View> random_view(std::mt19937_64& g, const Surface& surface, CameraKind kind,
                                double v_lo, double v_hi) {
  const double u = uniform(g, 0, 1), v = uniform(g, v_lo, v_hi);
  const Neighborhood<double> nb = neighborhood(surface, u, v);
  const auto cam = random_camera(g, kind, nb.position, nb.normal);
  if (!cam) return std::nullopt;
  const ScreenPoint<double> sp = project(*cam, nb.position);
  if (!sp.valid()) return std::nullopt;
  const Ray<double> ray = ray_from_screen(*cam, sp.ij);
  // Grazing views (|cos| < 0.2) leave the arbiter's tangent regime; tested separately.
  if (!ray.valid() || std::abs(ray.direction.dot(nb.normal)) < 0.2) return std::nullopt;
  const double t = (nb.position - ray.origin).dot(ray.direction);
  const auto jfd = ray_cast_jacobian(*cam, surface, sp.ij, Vec3<double>(u, v, t));
  if (!jfd) return std::nullopt;
  return View{*cam, nb, sp.ij, t, *jfd};
}

}  // namespace dgtex::test
