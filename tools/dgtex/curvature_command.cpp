#include "curvature_command.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dgtex/mesh/curvature.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::cli {

namespace {

/// An orthographic, z-buffered picture of the mesh seen from direction (1, −1.5, 1), each pixel
/// the barycentric blend of its vertex colours, lit by the interpolated normal.
std::string render_png(const Mesh& m, const std::vector<Vec3<double>>& colour,
                       const std::string& path) {
  const int size = 512;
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
            (w0 * m.normals[t[0]] + w1 * m.normals[t[1]] + w2 * m.normals[t[2]]).normalized();
        const double light = 0.35 + 0.65 * std::abs(n.dot(view));
        const Vec3<double> col = w0 * colour[t[0]] + w1 * colour[t[1]] + w2 * colour[t[2]];
        for (int ch = 0; ch < 3; ++ch)
          im.at(x, y, ch) = float(srgb_to_linear(float(col(ch))) * light);
      }
  }
  return save_image(im, path);
}

}  // namespace

CLI::App* add_curvature_command(CLI::App& app, CurvatureOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "curvature", "Per-vertex curvature from the vertex normals (seed §3), written as PLY");
  cmd->add_option("input", o.input, "Mesh: .obj, .gltf, .glb or .ply")->required();
  cmd->add_option("-o,--output", o.output, "Output .ply (ASCII)")->capture_default_str();
  cmd->add_option("--png", o.png, "Also write a false-colour picture of H to this PNG");
  return cmd;
}

int run_curvature(const CurvatureOptions& o) {
  const MeshLoad l = load_mesh(o.input);
  if (!l.ok()) {
    std::cerr << "dgtex curvature: " << l.error << '\n';
    return 1;
  }
  const Mesh& m = l.mesh;
  const std::vector<VertexCurvature> c = vertex_curvatures(m);
  std::vector<double> magnitude;
  for (const auto& v : c)
    if (v.valid) magnitude.push_back(std::abs(v.mean));
  std::sort(magnitude.begin(), magnitude.end());
  const double range =
      magnitude.empty() ? 1 : std::max(magnitude[magnitude.size() * 98 / 100], 1e-12);
  std::ofstream out(o.output);
  if (!out) {
    std::cerr << "dgtex curvature: " << o.output << ": cannot write\n";
    return 1;
  }
  out << "ply\nformat ascii 1.0\ncomment dgtex curvature: kappa1 >= kappa2, H, K; colour = H\n"
      << "element vertex " << m.vertex_count() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float kappa1\nproperty float kappa2\nproperty float mean\nproperty float "
         "gaussian\n"
      << "property float d1x\nproperty float d1y\nproperty float d1z\n"
      << "property float d2x\nproperty float d2y\nproperty float d2z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  int invalid = 0;
  std::vector<Vec3<double>> colours;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const VertexCurvature& k = c[v];
    invalid += !k.valid;
    const double t = std::clamp(k.mean / range, -1.0, 1.0);  // blue < 0 < red, white at 0
    const int r = int(255 * (t < 0 ? 1 + t : 1)), g = int(255 * (1 - std::abs(t))),
              b = int(255 * (t > 0 ? 1 - t : 1));
    colours.emplace_back(r / 255.0, g / 255.0, b / 255.0);
    const auto& p = m.positions[v];
    out << p(0) << ' ' << p(1) << ' ' << p(2) << ' ' << k.kappa1 << ' ' << k.kappa2 << ' ' << k.mean
        << ' ' << k.gaussian << ' ' << k.direction1(0) << ' ' << k.direction1(1) << ' '
        << k.direction1(2) << ' ' << k.direction2(0) << ' ' << k.direction2(1) << ' '
        << k.direction2(2) << ' ' << r << ' ' << g << ' ' << b << '\n';
  }
  for (const auto& t : m.triangles)
    out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if (!out) {
    std::cerr << "dgtex curvature: " << o.output << ": write failed\n";
    return 1;
  }
  if (!o.png.empty()) {
    if (const std::string e = render_png(m, colours, o.png); !e.empty()) {
      std::cerr << "dgtex curvature: " << e << '\n';
      return 1;
    }
  }
  nlohmann::ordered_json j;
  j["input"] = o.input;
  j["output"] = o.output;
  if (!o.png.empty()) j["png"] = o.png;
  j["vertices"] = m.vertex_count();
  j["triangles"] = m.triangles.size();
  j["invalid_vertices"] = invalid;
  j["mean_curvature_colour_range"] = range;
  std::cout << j.dump(2) << '\n';
  return 0;
}

}  // namespace dgtex::cli
