#include "texture_scenes.hpp"

#include <cmath>
#include <stdexcept>

namespace dgtex::bench {

namespace {

Image checker(int n, int checks) {
  Image im = make_image(n, n, 3);
  const int size = n / checks;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float v = ((x / size + y / size) % 2) ? 0.9f : 0.05f;
      for (int c = 0; c < 3; ++c)
        im.at(x, y, c) = v * (c == 2 ? 0.8f : 1.0f);
    }
  return im;
}

Image grid(int n, int spacing, int line) {
  Image im = make_image(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool on = x % spacing < line || y % spacing < line;
      for (int c = 0; c < 3; ++c)
        im.at(x, y, c) = on ? 0.95f : 0.1f;
    }
  return im;
}

Camera<double> camera(const Vec3<double>& eye, const Vec3<double>& target, double fov, int w,
                      int h) {
  const auto v = look_at_view<double>(eye, target, Vec3<double>(0, 0, 1));
  return make_camera<double>(Mat4<double>::Identity(), *v,
                             perspective_projection<double>(fov, double(w) / h, 0.05, 1000),
                             screen_map<double>(w, h), w, h);
}

}  // namespace

Scene make_scene(const std::string& name, int texture_size) {
  Scene s;
  s.name = name;
  if (name == "checker-plane") {
    // 400 × 400 units, the texture's 64 checks repeated 16 times: a horizon full of detail.
    s.plane = Plane<double>{Vec3<double>(-200, -200, 0), Vec3<double>(400, 0, 0),
                            Vec3<double>(0, 400, 0)};
    s.camera = camera(Vec3<double>(0, -190, 1.5), Vec3<double>(0, 0, 0), 1.0, s.width, s.height);
    s.texture = checker(texture_size, 64);
  } else if (name == "grid-plane") {
    s.plane =
        Plane<double>{Vec3<double>(-20, -20, 0), Vec3<double>(40, 0, 8), Vec3<double>(0, 40, 3)};
    s.camera = camera(Vec3<double>(-4, -26, 4), Vec3<double>(0, -5, 0), 0.9, s.width, s.height);
    s.texture = grid(texture_size, 16, 2);
  } else if (name == "earth-sphere") {
    // Debian's assimp-testmodels: an equirectangular photograph made for the spherical map.
    s.kind = Scene::Kind::sphere;
    s.sphere = Sphere<double>{1};
    s.camera = camera(Vec3<double>(2.6, -1.2, 0.9), Vec3<double>(0, 0, 0), 0.8, s.width, s.height);
    const ImageLoad earth = load_image(kEarthSpherical);
    if (!earth.ok()) throw std::runtime_error(earth.error);
    s.texture = earth.image;
  } else if (name == "checker-sphere") {
    s.kind = Scene::Kind::sphere;
    s.sphere = Sphere<double>{1};
    s.camera = camera(Vec3<double>(2.2, -1.6, 1.1), Vec3<double>(0, 0, 0), 0.9, s.width, s.height);
    s.texture = checker(texture_size, 32);
  } else {
    throw std::invalid_argument("unknown scene " + name);
  }
  return s;
}

std::optional<Vec2<double>> Scene::uv_at(Vec2<double> ij) const {
  const Ray<double> ray = ray_from_screen(camera, ij);
  if (!ray.valid()) return std::nullopt;
  if (kind == Kind::plane) {
    const Vec3<double> n = plane.edge_u.cross(plane.edge_v);
    const double dn = ray.direction.dot(n);
    if (std::abs(dn) < 1e-12) return std::nullopt;
    const double t = (plane.origin - ray.origin).dot(n) / dn;
    if (t <= 0) return std::nullopt;
    const Vec3<double> rel = ray.origin + t * ray.direction - plane.origin;
    // Solve rel = u a + v b (a, b span the plane) by the 2×2 normal equations.
    Mat2<double> g;
    g << plane.edge_u.dot(plane.edge_u), plane.edge_u.dot(plane.edge_v),
        plane.edge_u.dot(plane.edge_v), plane.edge_v.dot(plane.edge_v);
    const Vec2<double> uv =
        (g.inverse() * Eigen::Vector2d(rel.dot(plane.edge_u), rel.dot(plane.edge_v))).transpose();
    if (uv.minCoeff() < 0 || uv.maxCoeff() > 1) return std::nullopt;
    return uv;
  }
  const double b = ray.origin.dot(ray.direction), c = ray.origin.squaredNorm() - 1;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= 0) return std::nullopt;
  const Vec3<double> p = ray.origin + t * ray.direction;
  double u = std::atan2(p(1), p(0)) / (2 * std::numbers::pi);
  if (u < 0) u += 1;
  return Vec2<double>(u, std::asin(std::clamp(p(2), -1.0, 1.0)) / std::numbers::pi + 0.5);
}

std::vector<Lookup> Scene::lookups() const {
  std::vector<Lookup> out;
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const Vec2<double> ij = pixel_center<double>(col, row);
      const auto uv = uv_at(ij);
      if (!uv) continue;
      const Neighborhood<double> nb = kind == Kind::plane
                                          ? neighborhood(plane, (*uv)(0), (*uv)(1))
                                          : neighborhood(sphere, (*uv)(0), (*uv)(1));
      const TextureJacobian<double> j =
          jacobian_by_slide(camera, nb.position, nb.normal, nb.tangents);
      Lookup l;
      l.pixel = row * width + col;
      l.uv = uv->cast<float>();
      l.j = j.cast<float>();
      out.push_back(l);
    }
  return out;
}

}  // namespace dgtex::bench
