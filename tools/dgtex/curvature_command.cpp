#include "curvature_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dgtex/io/atomic_file.hpp"
#include "dgtex/mesh/curvature.hpp"
#include "dgtex/render/mesh_preview.hpp"
#include "dgtex/texture/image.hpp"
#include "same_file.hpp"

namespace dgtex::cli {

CLI::App* add_curvature_command(CLI::App& app, CurvatureOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "curvature", "Per-vertex curvature from the vertex normals (seed §3), written as PLY");
  cmd->add_option("input", o.input, "Mesh: .obj, .gltf, .glb or .ply")->required();
  cmd->add_option("-o,--output", o.output, "Output .ply (ASCII)")->capture_default_str();
  cmd->add_option("--png", o.png, "Also write a false-colour picture of H to this PNG");
  return cmd;
}

namespace {

/// `message` with the temporary file's name replaced by the file it stands for.
std::string naming(std::string message, const std::string& tmp, const std::string& path) {
  for (std::size_t at = message.find(tmp); at != std::string::npos; at = message.find(tmp, at))
    message.replace(at, tmp.size(), path), at += path.size();
  return message;
}
}  // namespace

int run_curvature(const CurvatureOptions& o) {
  // An output that resolves to the input (or the PNG to the PLY) is a usage error: nothing is
  // read or written.
  if (same_file(o.input, o.output) ||
      (!o.png.empty() &&
       (same_file(o.input, o.png) || same_file(o.output, o.png) || o.png == o.output))) {
    std::cerr << "dgtex curvature: an output is the input (or both outputs are one file)\n";
    return 2;
  }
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
  // The PLY and the PNG are all or nothing: both go to temporary siblings, and only when both
  // are written are both renamed over their targets (on any failure, neither target changes).
  const std::string ply_tmp = temporary_sibling(o.output);
  const std::string png_tmp = o.png.empty() ? std::string() : temporary_sibling(o.png);
  const auto fail = [&](const std::string& e) {
    std::error_code ec;
    std::filesystem::remove(ply_tmp, ec);
    if (!png_tmp.empty()) std::filesystem::remove(png_tmp, ec);
    std::cerr << "dgtex curvature: " << e << '\n';
    return 1;
  };
  if (const std::string e =
          save_ply(ply_tmp, m, columns, rgb, "dgtex curvature: kappa1 >= kappa2, H, K; colour = H");
      !e.empty())
    return fail(naming(e, ply_tmp, o.output));
  if (!o.png.empty())
    if (const std::string e = save_image(render::mesh_preview(m, colours), png_tmp); !e.empty())
      return fail(naming(e, png_tmp, o.png));
  if (const std::string e = commit_file(ply_tmp, o.output); !e.empty()) return fail(e);
  if (!o.png.empty())
    if (const std::string e = commit_file(png_tmp, o.png); !e.empty()) return fail(e);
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
