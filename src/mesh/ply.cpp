// PLY (Turk 1994) reading: ASCII and binary (either byte order) files with a vertex element
// (x y z, optional nx ny nz and a texture coordinate pair) and a face element with a
// vertex_indices list. Every other element and property is parsed and skipped. Debian ships no
// PLY library among this project's dependencies, and the format is a header plus tables, so
// it is read here; every read is bounds-checked and errors name the file and the header line
// or the element.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include "dgtex/io/atomic_file.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "loaded_mesh.hpp"

namespace dgtex {

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> parse_type(const std::string& s) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::i8},   {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16}, {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},   {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32}, {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  for (const auto& [name, type] : names)
    if (s == name) return type;
  return std::nullopt;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 1;
}

bool is_integer(Type t) {
  return t != Type::f32 && t != Type::f64;
}

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;  ///< lists: the type of the leading count
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
  int header_line = 0;
};

enum class Format { ascii, binary_le, binary_be };

/// Reads the values after the header, as doubles, from ASCII tokens or binary scalars.
class Body {
 public:
  Body(const std::string& data, std::size_t pos, Format format)
      : d_(data), pos_(pos), format_(format) {}

  /// False at the end of the data or on a malformed token.
  bool read(Type t, double& out) {
    if (format_ == Format::ascii) return read_token(t, out);
    const std::size_t n = type_size(t);
    if (d_.size() - pos_ < n) return false;
    unsigned char b[8];
    std::memcpy(b, d_.data() + pos_, n);
    pos_ += n;
    const bool swap =
        (format_ == Format::binary_be) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case Type::i8:
        out = static_cast<std::int8_t>(b[0]);
        break;
      case Type::u8:
        out = b[0];
        break;
      case Type::i16:
        out = scalar<std::int16_t>(b);
        break;
      case Type::u16:
        out = scalar<std::uint16_t>(b);
        break;
      case Type::i32:
        out = scalar<std::int32_t>(b);
        break;
      case Type::u32:
        out = scalar<std::uint32_t>(b);
        break;
      case Type::f32:
        out = scalar<float>(b);
        break;
      case Type::f64:
        out = scalar<double>(b);
        break;
    }
    return true;
  }

  /// The place of item `i` of `element` for a message after "path:": "L: vertex 7: " with the
  /// line L (ASCII) or " vertex 7 (byte B): " (binary).
  std::string at(const std::string& element, std::size_t i) const {
    const std::string item = element + " " + std::to_string(i);
    if (format_ != Format::ascii) return " " + item + " (byte " + std::to_string(pos_) + "): ";
    const auto line = 1 + std::count(d_.begin(), d_.begin() + std::ptrdiff_t(pos_), '\n');
    return std::to_string(line) + ": " + item + ": ";
  }

 private:
  template <class T>
  static double scalar(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return double(v);
  }

  bool read_token(Type t, double& out) {
    while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_])))
      ++pos_;
    const char* first = d_.data() + pos_;
    const char* last = d_.data() + d_.size();
    if (first == last) return false;
    std::from_chars_result r;
    if (is_integer(t)) {
      long long v = 0;
      r = std::from_chars(first, last, v);
      out = double(v);
    } else {
      r = std::from_chars(first, last, out);
    }
    if (r.ec != std::errc() || (r.ptr != last && !std::isspace(static_cast<unsigned char>(*r.ptr))))
      return false;
    pos_ = std::size_t(r.ptr - d_.data());
    return true;
  }

  const std::string& d_;
  std::size_t pos_;
  Format format_;
};

}  // namespace

MeshLoad load_ply(const std::string& path) {
  MeshLoad out;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.error = path + ": cannot open";
    return out;
  }
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& what) {
    out.error = path + ":" + what;
    out.mesh = Mesh{};
    return out;
  };

  // The header: ASCII lines up to and including "end_header".
  std::vector<Element> elements;
  std::optional<Format> format;
  std::size_t pos = 0;
  int line_no = 0;
  bool ended = false;
  while (!ended) {
    if (pos >= data.size()) return fail(" no end_header line");
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    std::string line = data.substr(pos, eol - pos);
    pos = std::min(eol + 1, data.size());
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = std::to_string(line_no) + ": ";
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (line_no == 1) {
      if (line != "ply") return fail("1: not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (key == "format") {
      std::string f, version;
      words >> f >> version;
      if (f == "ascii")
        format = Format::ascii;
      else if (f == "binary_little_endian")
        format = Format::binary_le;
      else if (f == "binary_big_endian")
        format = Format::binary_be;
      else
        return fail(at + "unknown format '" + f + "'");
      if (version != "1.0") return fail(at + "unsupported version '" + version + "'");
    } else if (key == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || words.fail() || count < 0)
        return fail(at + "expected 'element <name> <count>'");
      e.count = std::size_t(count);
      e.header_line = line_no;
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) return fail(at + "property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        const auto ct = parse_type(count_type), it = parse_type(item_type);
        if (!ct || !it || !is_integer(*ct) || p.name.empty())
          return fail(at + "expected 'property list <integer type> <type> <name>'");
        p.list = true, p.count_type = *ct, p.type = *it;
      } else {
        words >> p.name;
        const auto t = parse_type(type);
        if (!t || p.name.empty()) return fail(at + "expected 'property <type> <name>'");
        p.type = *t;
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      ended = true;
    }
    // Any other line is skipped as a comment: Blender 2.4x wrote its "Created by ..." line
    // without the keyword (assimp-testmodels' Wuson.ply). A misspelt element still fails, at
    // its first property ("property before any element") or in the data.
  }
  if (!format) return fail(" no format line in the header");

  Mesh& m = out.mesh;
  Body body(data, pos, *format);
  bool has_vertices = false, has_faces = false, has_normals = false, has_uvs = false;
  for (const Element& e : elements) {
    const std::string at = std::to_string(e.header_line) + ": element '" + e.name + "' ";
    auto find = [&](std::initializer_list<const char*> names) {
      for (const char* n : names)
        for (std::size_t k = 0; k < e.properties.size(); ++k)
          if (!e.properties[k].list && e.properties[k].name == n) return int(k);
      return -1;
    };
    const bool vertex = e.name == "vertex" && !has_vertices;
    const bool face = e.name == "face" && !has_faces;
    int px = -1, py = -1, pz = -1, pnx = -1, pny = -1, pnz = -1, pu = -1, pv = -1, plist = -1;
    if (vertex) {
      px = find({"x"}), py = find({"y"}), pz = find({"z"});
      if (px < 0 || py < 0 || pz < 0) return fail(at + "has no x, y and z");
      pnx = find({"nx"}), pny = find({"ny"}), pnz = find({"nz"});
      pu = find({"s", "u", "texture_u", "texture_s"});
      pv = find({"t", "v", "texture_v", "texture_t"});
      has_normals = pnx >= 0 && pny >= 0 && pnz >= 0;
      has_uvs = pu >= 0 && pv >= 0;
      has_vertices = true;
    }
    if (face) {
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        if (e.properties[k].list &&
            (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index"))
          plist = int(k);
      if (plist < 0) return fail(at + "has no vertex_indices list");
      has_faces = true;
    }
    if (e.properties.empty()) continue;  // nothing to read, however large its count
    std::vector<double> values;
    std::vector<int> polygon;
    for (std::size_t i = 0; i < e.count; ++i) {
      values.assign(e.properties.size(), 0.0);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.list) {
          if (!body.read(p.type, values[k]))
            return fail(body.at(e.name, i) + "truncated or malformed '" + p.name + "'");
          continue;
        }
        double count = 0;
        if (!body.read(p.count_type, count) || count < 0)
          return fail(body.at(e.name, i) + "truncated or malformed count of '" + p.name + "'");
        const bool keep = face && int(k) == plist;
        if (keep) polygon.clear();
        for (long long c = 0; c < static_cast<long long>(count); ++c) {
          double x = 0;
          if (!body.read(p.type, x))
            return fail(body.at(e.name, i) + "truncated list '" + p.name + "'");
          if (!keep) continue;
          if (!(x >= 0 && x < double(m.positions.size())) || x != std::floor(x))
            return fail(body.at(e.name, i) + "vertex index " + number(x) + " out of range (" +
                        std::to_string(m.positions.size()) + " vertices)");
          polygon.push_back(int(x));
        }
        // Fan triangulation, as for OBJ; polygons of fewer than 3 vertices are dropped.
        if (keep)
          for (std::size_t c = 2; c < polygon.size(); ++c)
            m.triangles.push_back({polygon[0], polygon[c - 1], polygon[c]});
      }
      if (vertex) {
        m.positions.emplace_back(values[px], values[py], values[pz]);
        if (has_normals) m.normals.emplace_back(values[pnx], values[pny], values[pnz]);
        if (has_uvs) m.uvs.emplace_back(values[pu], values[pv]);
      }
    }
  }
  if (!has_vertices) return fail(" no vertex element");
  if (!has_faces || m.triangles.empty()) return fail(" no faces");
  detail::finish_loaded_mesh(out, path);
  return out;
}

std::string save_ply(const std::string& path, const Mesh& mesh,
                     const std::vector<PlyColumn>& columns,
                     const std::vector<std::array<std::uint8_t, 3>>& colours,
                     const std::string& comment) {
  const std::size_t n = mesh.vertex_count();
  if (const std::string e = validate_for_float(mesh); !e.empty()) return path + ": " + e;
  for (const PlyColumn& c : columns)
    if (c.values.size() != n)
      return path + ": column " + c.name + " has " + std::to_string(c.values.size()) +
             " values for " + std::to_string(n) + " vertices";
  if (!colours.empty() && colours.size() != n)
    return path + ": " + std::to_string(colours.size()) + " colours for " + std::to_string(n) +
           " vertices";
  std::ostringstream out;
  out.precision(9);
  out << "ply\nformat ascii 1.0\n";
  if (!comment.empty()) out << "comment " << comment << "\n";
  out << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  for (const PlyColumn& c : columns)
    out << "property float " << c.name << "\n";
  if (!colours.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3<double>& p = mesh.positions[v];
    out << p(0) << ' ' << p(1) << ' ' << p(2);
    for (const PlyColumn& c : columns)
      out << ' ' << c.values[v];
    if (!colours.empty())
      out << ' ' << int(colours[v][0]) << ' ' << int(colours[v][1]) << ' ' << int(colours[v][2]);
    out << '\n';
  }
  for (const auto& t : mesh.triangles)
    out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return write_text_atomically(path, out.str());
}

}  // namespace dgtex
