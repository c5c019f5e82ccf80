// PLY reading (src/mesh/ply.cpp): ASCII and both binary byte orders give the same mesh,
// skipped elements and properties, polygons, texture-coordinate names, every PLY file of
// assimp-testmodels, and malformed files reported with the file and the line or byte.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>

#include "dgtex/mesh/curvature.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/mesh/tangents.hpp"

#include "support/curvature_checks.hpp"

namespace dgtex {
namespace {

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

const char* const kHeader =
    "element vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\n"  // skipped
    "property double u\nproperty double v\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\n"  // a whole skipped element
    "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
    "end_header\n";

template <class T>
std::string bytes_of(T x, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof x);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  return std::string(b, sizeof(T));
}

/// The same quad (one 4-gon, uvs, an edge element) in the given PLY format.
std::string quad(const std::string& format) {
  const double p[4][5] = {{0, 0, 0, 0, 0}, {2, 0, 0, 1, 0}, {2, 1, 0.5, 1, 1}, {0, 1, 0, 0, 1}};
  std::string s = "ply\nformat " + format + " 1.0\ncomment test quad\n" + kHeader;
  if (format == "ascii") {
    for (const auto& v : p)
      s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) +
           " 255 " + std::to_string(v[3]) + " " + std::to_string(v[4]) + "\n";
    return s + "0 1\n7 4 0 1 2 3\n";
  }
  const bool be = format == "binary_big_endian";
  for (const auto& v : p) {
    for (int k = 0; k < 3; ++k)
      s += bytes_of(float(v[k]), be);
    s += char(255);
    s += bytes_of(v[3], be) + bytes_of(v[4], be);
  }
  s += bytes_of(std::int32_t(0), be) + bytes_of(std::int32_t(1), be);
  s += char(7);
  s += char(4);
  for (std::int32_t i : {0, 1, 2, 3})
    s += bytes_of(i, be);
  return s;
}

TEST(Ply, AsciiAndBothByteOrdersGiveTheSameMesh) {
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    const MeshLoad l = load_mesh(write("quad-" + format + ".ply", quad(format)));
    ASSERT_TRUE(l.ok()) << l.error;
    const Mesh& m = l.mesh;
    ASSERT_EQ(m.vertex_count(), 4u);
    ASSERT_EQ(m.triangles.size(), 2u);  // the 4-gon, fan-triangulated
    EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
    EXPECT_EQ(m.positions[2], Vec3<double>(2, 1, 0.5));
    ASSERT_EQ(m.uvs.size(), 4u);
    EXPECT_EQ(m.uvs[1], Vec2<double>(1, 0));
    EXPECT_EQ(m.normals.size(), 4u);  // none in the file: face-weighted ones
    EXPECT_NEAR(m.normals[0].norm(), 1, 1e-12);
  }
}

TEST(Ply, AssimpTestModelsLoad) {
  const std::string dir = "/usr/share/assimp/models/PLY/";
  if (!std::ifstream(dir + "Wuson.ply")) GTEST_SKIP() << "assimp-testmodels is not installed";
  const MeshLoad wuson = load_ply(dir + "Wuson.ply");
  ASSERT_TRUE(wuson.ok()) << wuson.error;
  EXPECT_EQ(wuson.mesh.vertex_count(), 11184u);
  EXPECT_EQ(wuson.mesh.triangles.size(), 3732u);
  EXPECT_EQ(wuson.mesh.uvs.size(), 11184u);  // s, t
  for (const auto& t : vertex_tangents(wuson.mesh))
    ASSERT_TRUE(t.dpdu.allFinite() && t.dpdv.allFinite());
  const std::size_t valid =
      test::expect_consistent_curvatures(wuson.mesh, vertex_curvatures(wuson.mesh));
  EXPECT_GE(valid, wuson.mesh.vertex_count() * 9 / 10);
  const std::pair<const char*, std::size_t> good[] = {
      {"cube.ply", 12}, {"cube_binary.ply", 12}, {"cube_uv.ply", 12}, {"float-color.ply", 1}};
  for (const auto& [name, triangles] : good) {
    const MeshLoad l = load_ply(dir + name);
    EXPECT_TRUE(l.ok()) << l.error;
    EXPECT_EQ(l.mesh.triangles.size(), triangles) << name;
  }
  // The package's broken files (its own loader's regression inputs) are refused, with the place.
  const std::pair<const char*, const char*> broken[] = {
      {"points.ply", "points.ply: no faces"},  // a point cloud
      // a vertex list property that the data do not have
      {"issue623.ply", "issue623.ply:14: vertex 0: truncated or malformed count of"},
      // truncated: 70051 vertices of 31 bytes do not fit
      {"pond.0.ply", "pond.0.ply: vertex 70048 (byte 2171788): truncated"}};
  for (const auto& [name, message] : broken)
    EXPECT_NE(load_ply(dir + name).error.find(message), std::string::npos) << name;
}

TEST(Ply, MalformedFilesNameTheFileAndPlace) {
  struct Case {
    const char* name;
    std::string bytes;
    const char* expected;  // a substring of the error, after the path
  };
  const std::string ascii = quad("ascii"), binary = quad("binary_little_endian");
  const std::string header_end = "end_header\n";
  const std::size_t body = ascii.find(header_end) + header_end.size();
  const Case cases[] = {
      {"not-ply.ply", "solid cube\n", ":1: not a PLY file"},
      {"no-end.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", ": no end_header"},
      {"misspelt.ply", "ply\nformat ascii 1.0\nelment vertex 3\nproperty float x\nend_header\n",
       ":4: property before any element"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", ":2: unknown format"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n",
       ":4: expected 'property <type> <name>'"},
      {"no-xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
       ":3: element 'vertex' has no x, y and z"},
      {"truncated-ascii.ply", ascii.substr(0, ascii.find('\n', body) + 1),
       ":19: vertex 1: truncated or malformed 'x'"},
      {"truncated-binary.ply", binary.substr(0, binary.size() - 3), " face 0 (byte"},
      {"word.ply", ascii.substr(0, body) + "0 0 zero 255 0 0\n",
       ":18: vertex 0: truncated or malformed 'z'"},
      {"range.ply", ascii.substr(0, ascii.rfind("7 4")) + "7 4 0 1 2 9\n",
       ": face 0: vertex index 9 out of range (4 vertices)"},
      {"nan.ply", ascii.substr(0, body) + "nan" + ascii.substr(body + ascii.substr(body).find(' ')),
       "vertex 0: non-finite position"},
      {"count.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "vertex 0 (byte"},
  };
  for (const Case& c : cases) {
    const std::string path = write(c.name, c.bytes);
    const MeshLoad l = load_ply(path);
    EXPECT_FALSE(l.ok()) << c.name;
    EXPECT_EQ(l.error.rfind(path, 0), 0u) << l.error;
    EXPECT_NE(l.error.find(c.expected), std::string::npos) << c.name << ": " << l.error;
  }
  EXPECT_NE(load_ply(::testing::TempDir() + "/absent.ply").error.find("cannot open"),
            std::string::npos);
}

}  // namespace
}  // namespace dgtex

namespace dgtex {
namespace {

TEST(Ply, CoordinatesOutsideFloatAreRefusedByTheFloatWriters) {
  // The mesh holds doubles; PLY and glTF outputs store floats, where 1e-200 is 0 and 1e200 ∞:
  // an error naming the vertex and the value, never a mesh of zeros written with success.
  for (const double x : {1e-200, 1e200}) {
    Mesh m;
    m.positions = {{0, 0, 0}, {x, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    const std::string ply = ::testing::TempDir() + "/float-range.ply";
    const std::string e = save_ply(ply, m, {}, {}, "");
    EXPECT_NE(e.find("vertex 1: position component"), std::string::npos) << e;
    EXPECT_NE(e.find("outside float's range"), std::string::npos) << e;
    const std::string g = save_gltf(m, {}, ::testing::TempDir() + "/float-range.gltf");
    EXPECT_NE(g.find("vertex 1: position component"), std::string::npos) << g;
  }
  Mesh ok;
  ok.positions = {{0, 0, 0}, {1e-30, 0, 0}, {0, 1e30, 0}};  // within float
  ok.triangles = {{0, 1, 2}};
  EXPECT_EQ(save_ply(::testing::TempDir() + "/float-ok.ply", ok, {}, {}, ""), "");
}

}  // namespace
}  // namespace dgtex
