#include "tangents_command.hpp"

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "dgtex/mesh/tangents.hpp"

namespace dgtex::cli {

CLI::App* add_tangents_command(CLI::App& app, TangentsOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "tangents", "Compute per-vertex texture tangents (seed §2) and write glTF with TANGENT");
  cmd->add_option("input", o.input, "Mesh: .obj, .gltf, .glb or .ply")->required();
  cmd->add_option("-o,--output", o.output, "Output .gltf or .glb")->capture_default_str();
  return cmd;
}

int run_tangents(const TangentsOptions& o) {
  const MeshLoad l = load_mesh(o.input);
  if (!l.ok()) {
    std::cerr << "dgtex tangents: " << l.error << '\n';
    return 1;
  }
  const std::vector<VertexTangent> t = vertex_tangents(l.mesh);
  std::vector<Vec4<double>> layout;
  int fallbacks = 0;
  for (const auto& v : t)
    layout.push_back(gltf_tangent(v)), fallbacks += v.fallback;
  if (const std::string e = save_gltf(l.mesh, layout, o.output); !e.empty()) {
    std::cerr << "dgtex tangents: " << e << '\n';
    return 1;
  }
  nlohmann::ordered_json j;
  j["input"] = o.input;
  j["output"] = o.output;
  j["vertices"] = l.mesh.vertex_count();
  j["triangles"] = l.mesh.triangles.size();
  j["fallback_tangents"] = fallbacks;
  if (!l.mesh.file_tangents.empty()) {  // compare with the file's own TANGENT
    double sum = 0, worst = 0;
    int n = 0, same_sign = 0;
    for (std::size_t v = 0; v < t.size(); ++v) {
      if (t[v].fallback) continue;
      const Vec3<double> ours = layout[v].head<3>(), theirs = l.mesh.file_tangents[v].head<3>();
      if (!(theirs.norm() > 0)) continue;
      const double c = std::clamp(ours.dot(theirs.normalized()), -1.0, 1.0);
      const double deg = std::acos(c) * 180 / std::numbers::pi;
      sum += deg, worst = std::max(worst, deg), ++n;
      same_sign += (layout[v](3) > 0) == (l.mesh.file_tangents[v](3) > 0);
    }
    j["file_tangents"]["compared"] = n;  // vertices with usable tangents on both sides
    if (n > 0) {
      j["file_tangents"]["mean_angle_deg"] = sum / n;
      j["file_tangents"]["max_angle_deg"] = worst;
      j["file_tangents"]["same_handedness"] = double(same_sign) / n;
    }
  }
  std::cout << j.dump(2) << '\n';
  return 0;
}

}  // namespace dgtex::cli
