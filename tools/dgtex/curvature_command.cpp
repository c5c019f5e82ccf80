#include "curvature_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dgtex/mesh/curvature.hpp"
#include "dgtex/render/mesh_preview.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::cli {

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
  int invalid = 0;
  std::vector<PlyColumn> columns = {{"kappa1", {}}, {"kappa2", {}}, {"mean", {}}, {"gaussian", {}},
                                    {"d1x", {}},    {"d1y", {}},    {"d1z", {}},  {"d2x", {}},
                                    {"d2y", {}},    {"d2z", {}}};
  std::vector<std::array<std::uint8_t, 3>> rgb;
  std::vector<Vec3<double>> colours;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const VertexCurvature& k = c[v];
    invalid += !k.valid;
    const double t = std::clamp(k.mean / range, -1.0, 1.0);  // blue < 0 < red, white at 0
    const int r = int(255 * (t < 0 ? 1 + t : 1)), g = int(255 * (1 - std::abs(t))),
              b = int(255 * (t > 0 ? 1 - t : 1));
    rgb.push_back({std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)});
    colours.emplace_back(r / 255.0, g / 255.0, b / 255.0);
    const double values[] = {k.kappa1,        k.kappa2,        k.mean,          k.gaussian,
                             k.direction1(0), k.direction1(1), k.direction1(2), k.direction2(0),
                             k.direction2(1), k.direction2(2)};
    for (std::size_t col = 0; col < columns.size(); ++col)
      columns[col].values.push_back(values[col]);
  }
  if (const std::string e = save_ply(o.output, m, columns, rgb,
                                     "dgtex curvature: kappa1 >= kappa2, H, K; colour = H");
      !e.empty()) {
    std::cerr << "dgtex curvature: " << e << '\n';
    return 1;
  }
  if (!o.png.empty()) {
    if (const std::string e = save_image(render::mesh_preview(m, colours), o.png); !e.empty()) {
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
