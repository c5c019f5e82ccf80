#include "dgtex/mesh/mesh.hpp"

#include "loaded_mesh.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>
#include <tuple>

namespace dgtex {

std::string validate(const Mesh& m) {
  const auto n = int(m.positions.size());
  if (!m.normals.empty() && m.normals.size() != m.positions.size())
    return "normals: " + std::to_string(m.normals.size()) + " for " + std::to_string(n) +
           " vertices";
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
    return "uvs: " + std::to_string(m.uvs.size()) + " for " + std::to_string(n) + " vertices";
  if (!m.face_materials.empty() && m.face_materials.size() != m.triangles.size())
    return "face materials: " + std::to_string(m.face_materials.size()) + " for " +
           std::to_string(m.triangles.size()) + " faces";
  if (m.faces.empty() != m.triangle_faces.empty() ||
      (!m.triangle_faces.empty() && m.triangle_faces.size() != m.triangles.size()))
    return "triangle faces: " + std::to_string(m.triangle_faces.size()) + " for " +
           std::to_string(m.triangles.size()) + " triangles and " + std::to_string(m.faces.size()) +
           " faces";
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 4; ++k) {
      const int v = m.faces[f][std::size_t(k)];
      if ((k < 3 || v != -1) && (v < 0 || v >= n))
        return "face " + std::to_string(f) + ": vertex index " + std::to_string(v) +
               " out of range (" + std::to_string(n) + " vertices)";
    }
  for (std::size_t t = 0; t < m.triangle_faces.size(); ++t) {
    const int f = m.triangle_faces[t];
    if (f < 0 || f >= int(m.faces.size()))
      return "triangle " + std::to_string(t) + ": face " + std::to_string(f) + " out of range";
    for (int k = 0; k < 3; ++k)
      if (std::find(m.faces[std::size_t(f)].begin(), m.faces[std::size_t(f)].end(),
                    m.triangles[t][std::size_t(k)]) == m.faces[std::size_t(f)].end())
        return "triangle " + std::to_string(t) + ": vertex " +
               std::to_string(m.triangles[t][std::size_t(k)]) + " is not a corner of face " +
               std::to_string(f);
  }
  for (int v = 0; v < n; ++v) {
    if (!m.positions[v].allFinite()) return "vertex " + std::to_string(v) + ": non-finite position";
    if (!m.normals.empty() && !m.normals[v].allFinite())
      return "vertex " + std::to_string(v) + ": non-finite normal";
    if (!m.uvs.empty() && !m.uvs[v].allFinite())
      return "vertex " + std::to_string(v) + ": non-finite uv";
  }
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= n)
        return "face " + std::to_string(f) + ": vertex index " + std::to_string(t[k]) +
               " out of range (" + std::to_string(n) + " vertices)";
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return "face " + std::to_string(f) + ": repeated vertex " + std::to_string(t[0]) + "/" +
             std::to_string(t[1]) + "/" + std::to_string(t[2]);
  }
  return {};
}

std::string validate_for_float(const Mesh& m) {
  if (std::string e = validate(m); !e.empty()) return e;
  const auto check = [](const auto& values, const char* what) -> std::string {
    for (std::size_t v = 0; v < values.size(); ++v)
      for (int c = 0; c < int(values[v].size()); ++c) {
        const double x = values[v](c);
        const float f = float(x);
        if (!std::isfinite(f) || (x != 0 && f == 0)) {
          char text[32];
          std::snprintf(text, sizeof text, "%.6g", x);
          return "vertex " + std::to_string(v) + ": " + what + " component " + text +
                 " is outside float's range, which the output stores (it would be " +
                 (std::isfinite(f) ? "0" : "infinite") + ")";
        }
      }
    return {};
  };
  if (std::string e = check(m.positions, "position"); !e.empty()) return e;
  if (std::string e = check(m.normals, "normal"); !e.empty()) return e;
  return check(m.uvs, "uv");
}

std::vector<Vec3<double>> face_weighted_normals(const Mesh& m) {
  std::vector<Vec3<double>> n(m.positions.size(), Vec3<double>::Zero());
  for (const auto& t : m.triangles) {
    // |(p1 − p0) × (p2 − p0)| = 2·area: the cross product is the area-weighted face normal.
    const Vec3<double> c =
        (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    for (int k = 0; k < 3; ++k)
      n[t[k]] += c;
  }
  for (auto& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3<double>(v / len) : Vec3<double>(0, 0, 1);  // isolated: any unit normal
  }
  return n;
}

namespace {

bool obj_space(char c) {
  return c == ' ' || c == '\t';
}

/// A decimal number as the whole token (an optional sign, no hex, no inf or nan), finite.
bool obj_number(std::string_view token) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  double x = 0;
  const auto [end, ec] =
      std::from_chars(token.data(), token.data() + token.size(), x, std::chars_format::general);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(x);
}

/// An OBJ index (1-based, or negative: relative), within int's range and not 0.
bool obj_index(std::string_view token) {
  long long i = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
  return ec == std::errc() && end == token.data() + token.size() && i != 0 &&
         i >= -std::numeric_limits<int>::max() && i <= std::numeric_limits<int>::max();
}

/// The largest material library read (real ones are a few KiB).
constexpr std::uintmax_t kMaxMtlBytes = std::uintmax_t(64) << 20;

std::string check_obj_numbers(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::vector<std::string_view> tokens;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && obj_space(line[i]))
        ++i;
      if (i == line.size() || line[i] == '#' || line[i] == '\r') break;
      const std::size_t start = i;
      while (i < line.size() && !obj_space(line[i]) && line[i] != '\r')
        ++i;
      tokens.emplace_back(line.data() + start, i - start);
    }
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    const auto here = [&] { return path + ":" + std::to_string(number) + ": "; };
    if (key == "v" || key == "vt" || key == "vn") {
      for (std::size_t k = 1; k < tokens.size(); ++k)
        if (!obj_number(tokens[k])) return here() + "not a finite number in '" + line + "'";
      if (tokens.size() - 1 < (key == "vt" ? 2u : 3u))
        return here() + "too few coordinates in '" + line + "'";
    } else if (key == "mtllib") {
      // tinyobjloader reads a material library whole, whatever it is: one that is a device
      // (a link to /dev/zero), a pipe or huge would hang or exhaust memory inside it.
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::filesystem::path lib =
            std::filesystem::path(path).parent_path() / std::string(tokens[k]);
        std::error_code ec;
        const auto status = std::filesystem::status(lib, ec);
        if (ec || !std::filesystem::exists(status)) continue;  // missing: tinyobjloader warns
        if (!std::filesystem::is_regular_file(status))
          return here() + "mtllib " + std::string(tokens[k]) +
                 ": not a regular file (a directory, device or pipe)";
        if (std::filesystem::file_size(lib, ec) > kMaxMtlBytes)
          return here() + "mtllib " + std::string(tokens[k]) + ": larger than " +
                 std::to_string(kMaxMtlBytes >> 20) + " MiB";
      }
    } else if (key == "f") {
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        std::string_view t = tokens[k];
        for (int part = 0; part < 3 && !t.empty(); ++part) {
          const std::size_t slash = t.find('/');
          const std::string_view index = t.substr(0, slash);
          if ((part == 0 || !index.empty()) && !obj_index(index))
            return here() + "not a vertex index in range in '" + line + "'";
          t = slash == std::string_view::npos ? std::string_view() : t.substr(slash + 1);
        }
      }
    }
  }
  return {};
}

}  // namespace

MeshLoad load_obj(const std::string& path) {
  MeshLoad out;
  if (!std::ifstream(path)) {
    out.error = path + ": cannot open";
    return out;
  }
  // tinyobjloader reads an unparsable number (e.g. "nan", "0x10") as 0 and an index past int's
  // range as something else, without a word; check the vertex and face lines first, tokenised
  // as tinyobjloader tokenises them (spaces and tabs, leading ones skipped), so that a
  // malformed file is reported with its line, not silently fixed.
  if (const std::string e = check_obj_numbers(path); !e.empty()) {
    out.error = e;
    return out;
  }
  tinyobj::ObjReaderConfig config;
  // Polygons are kept as the file gives them (faces for MikkTSpace) and triangulated here:
  // a quad along its shorter diagonal, as tinyobjloader's own triangulation does, larger
  // polygons as a fan.
  config.triangulate = false;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    out.error = path + ": " + (reader.Error().empty() ? "cannot parse" : reader.Error());
    while (!out.error.empty() && (out.error.back() == '\n'))
      out.error.pop_back();
    return out;
  }
  const tinyobj::attrib_t& a = reader.GetAttrib();
  const int nv = int(a.vertices.size() / 3), nn = int(a.normals.size() / 3),
            nt = int(a.texcoords.size() / 2);
  Mesh& m = out.mesh;
  std::map<std::tuple<int, int, int>, int> unique;  // (v, vn, vt) → vertex
  bool has_normals = true, has_uvs = true;
  const std::vector<tinyobj::material_t>& materials = reader.GetMaterials();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (const tinyobj::material_t& mt : materials) {
    std::string tex = mt.diffuse_texname;
    std::replace(tex.begin(), tex.end(), '\\', '/');  // MilkShape and others write .\x.jpg
    m.materials.push_back(
        {mt.name, tex.empty() ? std::string() : (dir / tex).lexically_normal().string()});
  }
  int face = 0;
  std::vector<int> polygon;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    std::size_t k = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++face) {
      const std::size_t corners = shape.mesh.num_face_vertices[f];
      if (corners > idx.size() - k) {
        out.error = path + ": face " + std::to_string(face) + " (shape '" + shape.name +
                    "') lists more corners than the file has indices";
        return out;
      }
      const int id = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      const int material = id >= 0 && id < int(materials.size()) ? id : -1;
      polygon.clear();
      for (std::size_t c = 0; c < corners; ++c, ++k) {
        const tinyobj::index_t& i = idx[k];
        if (i.vertex_index < 0 || i.vertex_index >= nv || i.normal_index >= nn ||
            i.texcoord_index >= nt) {
          out.error = path + ": face " + std::to_string(face) + " (shape '" + shape.name +
                      "') references a vertex, normal or uv out of range";
          return out;
        }
        has_normals = has_normals && i.normal_index >= 0;
        has_uvs = has_uvs && i.texcoord_index >= 0;
        const auto key = std::make_tuple(i.vertex_index, i.normal_index, i.texcoord_index);
        auto [it, fresh] = unique.try_emplace(key, int(m.positions.size()));
        if (fresh) {
          const int v = i.vertex_index;
          m.positions.emplace_back(a.vertices[3 * v], a.vertices[3 * v + 1], a.vertices[3 * v + 2]);
          m.normals.push_back(i.normal_index >= 0 ? Vec3<double>(a.normals[3 * i.normal_index],
                                                                 a.normals[3 * i.normal_index + 1],
                                                                 a.normals[3 * i.normal_index + 2])
                                                  : Vec3<double>::Zero());
          m.uvs.push_back(i.texcoord_index >= 0
                              ? Vec2<double>(a.texcoords[2 * i.texcoord_index],
                                             a.texcoords[2 * i.texcoord_index + 1])
                              : Vec2<double>::Zero());
        }
        polygon.push_back(it->second);
      }
      if (polygon.size() < 3) continue;  // tinyobjloader drops these already
      auto add = [&](int x, int y, int z) {
        m.triangles.push_back(
            {polygon[std::size_t(x)], polygon[std::size_t(y)], polygon[std::size_t(z)]});
        m.triangle_faces.push_back(int(m.faces.size()) - 1);
        if (!materials.empty()) m.face_materials.push_back(material);
      };
      if (polygon.size() <= 4) {
        m.faces.push_back(
            {polygon[0], polygon[1], polygon[2], polygon.size() == 4 ? polygon[3] : -1});
        if (polygon.size() == 3) {
          add(0, 1, 2);
        } else {
          // tinyobjloader's rule, in its float arithmetic: split along the shorter diagonal.
          auto p = [&](int c) {
            const int v = idx[k - 4 + std::size_t(c)].vertex_index;
            return Vec3<float>(a.vertices[3 * v], a.vertices[3 * v + 1], a.vertices[3 * v + 2]);
          };
          if ((p(2) - p(0)).squaredNorm() < (p(3) - p(1)).squaredNorm())
            add(0, 1, 2), add(0, 2, 3);
          else
            add(0, 1, 3), add(1, 2, 3);
        }
      } else {
        for (std::size_t c = 2; c < polygon.size(); ++c) {
          m.faces.push_back({polygon[0], polygon[c - 1], polygon[c], -1});
          add(0, int(c) - 1, int(c));
        }
      }
    }
  }
  if (m.triangles.empty()) {
    out.error = path + ": no faces";
    return out;
  }
  if (!has_normals) m.normals.clear();
  if (!has_uvs) m.uvs.clear();
  detail::finish_loaded_mesh(out, path);
  return out;
}

void detail::finish_loaded_mesh(MeshLoad& out, const std::string& path) {
  Mesh& m = out.mesh;
  std::size_t kept = 0;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    m.triangles[kept] = t;
    if (!m.face_materials.empty()) m.face_materials[kept] = m.face_materials[f];
    if (!m.triangle_faces.empty()) m.triangle_faces[kept] = m.triangle_faces[f];
    ++kept;
  }
  m.triangles.resize(kept);
  if (!m.face_materials.empty()) m.face_materials.resize(kept);
  if (!m.triangle_faces.empty()) m.triangle_faces.resize(kept);
  if (m.triangles.empty()) {
    out.error = path + ": no faces with three distinct vertices";
    return;
  }
  if (const std::string e = validate(m); !e.empty()) {
    out.error = path + ": " + e;
    return;
  }
  const std::vector<Vec3<double>> fw = face_weighted_normals(m);
  if (m.normals.empty()) m.normals = fw;
  for (std::size_t v = 0; v < m.normals.size(); ++v) {
    const double len = m.normals[v].norm();
    m.normals[v] = len > 0 ? Vec3<double>(m.normals[v] / len) : fw[v];
  }
}

}  // namespace dgtex
