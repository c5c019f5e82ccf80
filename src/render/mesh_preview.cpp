#include "dgtex/render/mesh_preview.hpp"

#include <algorithm>
#include <cmath>

namespace dgtex::render {

Image mesh_preview(const Mesh& m, const std::vector<Vec3<double>>& colour, int size) {
  const Vec3<double> view = Vec3<double>(1, -1.5, 1).normalized();
  const Vec3<double> right = Vec3<double>(0, 0, 1).cross(view).normalized();
  const Vec3<double> up = view.cross(right);
  Vec2<double> lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& p : m.positions) {
    const Vec2<double> q(p.dot(right), p.dot(up));
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  const double scale = 0.9 * size / std::max((hi - lo).maxCoeff(), 1e-12);
  const Vec2<double> centre = (lo + hi) / 2;
  auto screen = [&](const Vec3<double>& p) {
    return Vec3<double>(size / 2.0 + scale * (p.dot(right) - centre(0)),
                        size / 2.0 - scale * (p.dot(up) - centre(1)), p.dot(view));
  };
  std::vector<Vec3<double>> normals = m.normals;
  if (normals.size() != m.positions.size()) {  // face-weighted: Σ of the incident faces' x × y
    normals.assign(m.positions.size(), Vec3<double>::Zero());
    for (const auto& t : m.triangles) {
      const Vec3<double> c =
          (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
      for (const int v : t)
        normals[std::size_t(v)] += c;
    }
  }
  Image im = make_image(size, size, 3);
  std::vector<double> depth(std::size_t(size) * size, -1e300);
  for (const auto& t : m.triangles) {
    const Vec3<double> a = screen(m.positions[t[0]]), b = screen(m.positions[t[1]]),
                       c = screen(m.positions[t[2]]);
    const double area = (b(0) - a(0)) * (c(1) - a(1)) - (c(0) - a(0)) * (b(1) - a(1));
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::floor(std::min({a(0), b(0), c(0)}))));
    const int x1 = std::min(size - 1, int(std::ceil(std::max({a(0), b(0), c(0)}))));
    const int y0 = std::max(0, int(std::floor(std::min({a(1), b(1), c(1)}))));
    const int y1 = std::min(size - 1, int(std::ceil(std::max({a(1), b(1), c(1)}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b(0) - px) * (c(1) - py) - (c(0) - px) * (b(1) - py)) / area;
        const double w1 = ((c(0) - px) * (a(1) - py) - (a(0) - px) * (c(1) - py)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a(2) + w1 * b(2) + w2 * c(2);
        double& d = depth[std::size_t(y) * size + x];
        if (z <= d) continue;  // nearer to the viewer = larger projection on view
        d = z;
        const Vec3<double> n =
            (w0 * normals[t[0]] + w1 * normals[t[1]] + w2 * normals[t[2]]).normalized();
        const double light = 0.35 + 0.65 * std::abs(n.dot(view));
        const Vec3<double> col = w0 * colour[t[0]] + w1 * colour[t[1]] + w2 * colour[t[2]];
        for (int ch = 0; ch < 3; ++ch)
          im.at(x, y, ch) = float(srgb_to_linear(float(col(ch))) * light);
      }
  }
  return im;
}

}  // namespace dgtex::render
