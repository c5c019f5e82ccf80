#include "tangents_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "dgtex/io/extension.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/mesh/tangents.hpp"
#include "same_file.hpp"

namespace dgtex::cli {

CLI::App* add_tangents_command(CLI::App& app, TangentsOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "tangents", "Compute texture tangents and write the mesh with them (glTF TANGENT or PLY)");
  cmd->add_option("input", o.input, "Mesh: .obj, .gltf, .glb or .ply")->required();
  cmd->add_option("-o,--output", o.output, "Output .gltf, .glb or .ply (by its extension)")
      ->capture_default_str();
  cmd->add_option("--method", o.method,
                  "mikktspace: MikkTSpace's per-corner tangents (what glTF and bakers assume); "
                  "seed: the note's §2 per-vertex tangents")
      ->check(CLI::IsMember({"mikktspace", "seed"}))
      ->capture_default_str();
  return cmd;
}

namespace {

enum class Writer { gltf, ply };

/// The mesh as PLY: normals, uvs (v up, as the PLY reader takes them) and the tangent columns.
std::string save_tangent_ply(const std::string& path, const Mesh& m,
                             const std::vector<Vec4<double>>& tangents, const std::string& method) {
  std::vector<PlyColumn> columns;
  auto column = [&](const char* name, auto get) {
    PlyColumn c{name, {}};
    c.values.reserve(m.vertex_count());
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      c.values.push_back(get(v));
    columns.push_back(std::move(c));
  };
  const char* n[3] = {"nx", "ny", "nz"};
  for (int k = 0; k < 3; ++k)
    column(n[k], [&](std::size_t v) { return m.normals[v](k); });
  if (!m.uvs.empty()) {
    column("s", [&](std::size_t v) { return m.uvs[v](0); });
    column("t", [&](std::size_t v) { return m.uvs[v](1); });
  }
  const char* t[4] = {"tx", "ty", "tz", "tw"};
  for (int k = 0; k < 4; ++k)
    column(t[k], [&](std::size_t v) { return tangents[v](k); });
  return save_ply(path, m, columns, {},
                  "dgtex tangents (" + method +
                      "): tw is the bitangent sign, bitangent = tw * n x t"
                      " along +v (s t with v up)");
}

}  // namespace

int run_tangents(const TangentsOptions& o) {
  Writer writer;
  if (has_extension(o.output, ".gltf") || has_extension(o.output, ".glb")) {
    writer = Writer::gltf;
  } else if (has_extension(o.output, ".ply")) {
    writer = Writer::ply;
  } else {
    std::cerr << "dgtex tangents: -o " << o.output
              << ": unknown output type (expected .gltf, .glb or .ply)\n";
    return 2;
  }
  if (same_file(o.input, o.output)) {
    std::cerr << "dgtex tangents: the output " << o.output << " is the input\n";
    return 2;
  }
  const MeshLoad l = load_mesh(o.input);
  if (!l.ok()) {
    std::cerr << "dgtex tangents: " << l.error << '\n';
    return 1;
  }
  // Per output vertex: the tangent (xyz, w), whether it fell back, and the input vertex it
  // came from (for the comparison with the file's own TANGENT).
  Mesh out;
  std::vector<Vec4<double>> tangents;
  std::vector<bool> fallback;
  std::vector<int> source;
  if (o.method == "mikktspace") {
    const MikkTSpaceResult r = mikktspace_tangents(l.mesh);
    if (!r.ok()) {
      std::cerr << "dgtex tangents: " << o.input << ": " << r.error << '\n';
      return 1;
    }
    out = split_by_corner_tangents(l.mesh, r.corners, tangents);
    fallback.resize(out.vertex_count()), source.resize(out.vertex_count());
    for (std::size_t t = 0; t < out.triangles.size(); ++t)
      for (std::size_t k = 0; k < 3; ++k) {
        const auto v = std::size_t(out.triangles[t][k]);
        fallback[v] = !r.corners[3 * t + k].derived;
        source[v] = l.mesh.triangles[t][k];
      }
  } else {
    out = l.mesh;
    for (const VertexTangent& v : vertex_tangents(l.mesh))
      tangents.push_back(mikktspace_layout(v)), fallback.push_back(v.fallback);
    for (std::size_t v = 0; v < out.vertex_count(); ++v)
      source.push_back(int(v));
  }
  const std::string e = writer == Writer::gltf
                            ? save_gltf(out, tangents, o.output)
                            : save_tangent_ply(o.output, out, tangents, o.method);
  if (!e.empty()) {
    std::cerr << "dgtex tangents: " << e << '\n';
    return 1;
  }
  nlohmann::ordered_json j;
  j["input"] = o.input;
  j["output"] = o.output;
  j["method"] = o.method;
  j["vertices"] = l.mesh.vertex_count();
  j["output_vertices"] = out.vertex_count();  // MikkTSpace splits where corners differ
  j["triangles"] = l.mesh.triangles.size();
  j["fallback_tangents"] = std::count(fallback.begin(), fallback.end(), true);
  if (!l.mesh.file_tangents.empty()) {  // compare with the file's own TANGENT
    double sum = 0, worst = 0;
    int n = 0, same_sign = 0;
    for (std::size_t v = 0; v < tangents.size(); ++v) {
      if (fallback[v]) continue;
      const Vec4<double>& file = l.mesh.file_tangents[std::size_t(source[v])];
      const Vec3<double> ours = tangents[v].head<3>(), theirs = file.head<3>();
      if (!(theirs.norm() > 0)) continue;
      const double c = std::clamp(ours.normalized().dot(theirs.normalized()), -1.0, 1.0);
      const double deg = std::acos(c) * 180 / std::numbers::pi;
      sum += deg, worst = std::max(worst, deg), ++n;
      same_sign += (tangents[v](3) > 0) == (file(3) > 0);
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
