// MikkTSpace against the real one: per-corner tangents that the original mikktspace.c computed
// (genTangSpaceDefault) for six real meshes, in tests/mesh/data/mikktspace/ (its README says
// how they were made). The inputs are read as that driver read them: tinyobjloader without
// triangulation, each corner with its own float attributes, quads as quads. Then the same
// meshes through dgtex's own loader (normals normalised, zero ones replaced) and the glTF
// writer's vertex split; and hand-made cases whose answer is known without MikkTSpace.
#include <gtest/gtest.h>

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

#include "dgtex/mesh/mesh.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/mesh/tangents.hpp"

namespace dgtex {
namespace {

const std::string kData = std::string(DGTEX_TEST_DATA) + "/mikktspace/";
const std::string kModels = "/usr/share/assimp/models/";

struct Reference {
  std::map<std::pair<int, int>, Vec4<float>> corners;  // (face, corner) → (t, sign)
};

Reference read_reference(const std::string& path) {
  Reference r;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    int f, c;
    float x, y, z, w;
    s >> f >> c >> x >> y >> z >> w;
    r.corners[{f, c}] = Vec4<float>(x, y, z, w);
  }
  return r;
}

/// The OBJ as the reference driver passed it: every corner a vertex of its own.
struct RawObj {
  std::vector<Vec3<float>> p, n;
  std::vector<Vec2<float>> uv;
  std::vector<std::array<int, 4>> faces;
};

RawObj read_raw(const std::string& path) {
  RawObj o;
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  tinyobj::ObjReader reader;
  EXPECT_TRUE(reader.ParseFromFile(path, config)) << path << ": " << reader.Error();
  const tinyobj::attrib_t& a = reader.GetAttrib();
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    std::size_t k = 0;
    for (unsigned corners : shape.mesh.num_face_vertices) {
      EXPECT_TRUE(corners == 3 || corners == 4) << path;
      std::array<int, 4> face{-1, -1, -1, -1};
      for (unsigned c = 0; c < corners; ++c, ++k) {
        const tinyobj::index_t& i = shape.mesh.indices[k];
        face[c] = int(o.p.size());
        o.p.emplace_back(a.vertices[3 * i.vertex_index], a.vertices[3 * i.vertex_index + 1],
                         a.vertices[3 * i.vertex_index + 2]);
        o.n.emplace_back(a.normals[3 * i.normal_index], a.normals[3 * i.normal_index + 1],
                         a.normals[3 * i.normal_index + 2]);
        o.uv.emplace_back(a.texcoords[2 * i.texcoord_index], a.texcoords[2 * i.texcoord_index + 1]);
      }
      o.faces.push_back(face);
    }
  }
  return o;
}

double angle(const Vec3<float>& a, const Vec3<float>& b) {
  const Vec3<double> x = a.cast<double>(), y = b.cast<double>();
  return std::atan2(x.cross(y).norm(), x.dot(y));  // accurate near 0
}

struct Case {
  std::string name, obj;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class MikkTSpaceReference : public testing::TestWithParam<Case> {};

TEST_P(MikkTSpaceReference, EveryCornerEqualsTheOriginal) {
  const Case c = GetParam();
  if (!std::ifstream(c.obj)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const Reference ref = read_reference(kData + c.name + ".tangents.txt");
  ASSERT_FALSE(ref.corners.empty());
  const RawObj o = read_raw(c.obj);
  const MikkTSpaceResult r = mikktspace({o.p, o.n, o.uv, o.faces});
  ASSERT_TRUE(r.ok()) << r.error;
  std::size_t compared = 0, identical = 0, first = 0;
  double worst = 0;
  for (std::size_t f = 0; f < o.faces.size(); first += o.faces[f][3] < 0 ? 3 : 4, ++f)
    for (int k = 0; k < (o.faces[f][3] < 0 ? 3 : 4); ++k) {
      const auto it = ref.corners.find({int(f), k});
      ASSERT_NE(it, ref.corners.end()) << c.name << " face " << f << " corner " << k;
      ASSERT_LT(first + std::size_t(k), r.corners.size());
      const CornerTangent& t = r.corners[first + std::size_t(k)];
      const double a = angle(t.tangent, it->second.head<3>());
      worst = std::max(worst, a);
      ASSERT_LT(a, 1e-4) << c.name << " face " << f << " corner " << k << ": ours " << t.tangent
                         << ", MikkTSpace " << it->second.head<3>();
      ASSERT_EQ(t.sign, it->second(3)) << c.name << " face " << f << " corner " << k;
      ++compared;
      identical += t.tangent == it->second.head<3>();
    }
  EXPECT_EQ(compared, ref.corners.size());
  EXPECT_EQ(first, r.corners.size());
  std::ostringstream w;
  w << worst;
  RecordProperty("worst_angle_rad", w.str());
  RecordProperty("bit_identical_corners",
                 std::to_string(identical) + "/" + std::to_string(compared));
  EXPECT_EQ(identical, compared) << "within 1e-4 rad, but not bit-identical to MikkTSpace";
}

/// Through dgtex's own loader and the Mesh entry point: normals are normalised there, and a
/// zero normal (spider has one) is replaced by the face-weighted one, so the corners around it
/// may differ from MikkTSpace's, which projects nothing at a zero normal. The goal: ≥ 99.9 %
/// of the corners within 0.01° with the same sign.
TEST_P(MikkTSpaceReference, TheLoadedMeshAgreesAtNearlyEveryCorner) {
  const Case c = GetParam();
  if (!std::ifstream(c.obj)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const Reference ref = read_reference(kData + c.name + ".tangents.txt");
  const MeshLoad l = load_obj(c.obj);
  ASSERT_TRUE(l.ok()) << l.error;
  const MikkTSpaceResult r = mikktspace_tangents(l.mesh);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.corners.size(), 3 * l.mesh.triangles.size());
  std::size_t agree = 0, total = 0;
  for (std::size_t t = 0; t < l.mesh.triangles.size(); ++t) {
    const int f = l.mesh.triangle_faces[t];
    const auto& face = l.mesh.faces[std::size_t(f)];
    for (std::size_t k = 0; k < 3; ++k) {
      const int corner =
          int(std::find(face.begin(), face.end(), l.mesh.triangles[t][k]) - face.begin());
      const Vec4<float> m = ref.corners.at({f, corner});
      const CornerTangent& x = r.corners[3 * t + k];
      ++total;
      agree += angle(x.tangent, m.head<3>()) < 0.01 * std::numbers::pi / 180 && x.sign == m(3);
    }
  }
  const double share = double(agree) / double(total);
  RecordProperty("agreement", std::to_string(share));
  EXPECT_GE(share, 0.999) << c.name << ": " << agree << " of " << total << " corners";
}

INSTANTIATE_TEST_SUITE_P(RealMeshes, MikkTSpaceReference,
                         testing::Values(Case{"spider", kModels + "OBJ/spider.obj"},
                                         Case{"WusonOBJ", kModels + "OBJ/WusonOBJ.obj"},
                                         Case{"CesiumMilkTruck", kData + "CesiumMilkTruck.obj"},
                                         Case{"duck", kData + "duck.obj"},
                                         Case{"sphere", kData + "sphere.obj"},
                                         Case{"BoxTextured", kData + "BoxTextured.obj"}),
                         [](const testing::TestParamInfo<Case>& i) { return i.param.name; });

/// A flat strip in the z = 0 plane, two quads side by side sharing the edge x = 1; the second
/// quad's UVs are mirrored in u (u runs back from 1 to 0), as on a mirrored UV island. At the
/// shared vertices MikkTSpace splits: the first quad's corners get +x with sign +1 (∂p/∂u = +x,
/// ∂p/∂v = +y, right-handed about +z), the mirrored quad's get −x with sign −1.
struct Strip {
  std::vector<Vec3<float>> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  std::vector<Vec3<float>> n = std::vector<Vec3<float>>(6, Vec3<float>(0, 0, 1));
  std::vector<Vec2<float>> uv{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {0, 1}};
  std::vector<std::array<int, 4>> faces{{0, 1, 2, 3}, {1, 4, 5, 2}};
};

TEST(MikkTSpace, SplitsAVertexWhereTheUvsAreMirrored) {
  const Strip s;
  const MikkTSpaceResult r = mikktspace({s.p, s.n, s.uv, s.faces});
  ASSERT_TRUE(r.ok()) << r.error;
  for (int k = 0; k < 4; ++k) {
    const CornerTangent& a = r.corners[std::size_t(k)];
    const CornerTangent& b = r.corners[4 + std::size_t(k)];
    EXPECT_TRUE(a.derived && b.derived);
    EXPECT_LT(angle(a.tangent, Vec3<float>(1, 0, 0)), 1e-6) << k;
    EXPECT_EQ(a.sign, 1) << k;
    EXPECT_LT(angle(b.tangent, Vec3<float>(-1, 0, 0)), 1e-6) << k;
    EXPECT_EQ(b.sign, -1) << k;
  }
}

TEST(MikkTSpace, FillsZeroAreaUvFacesFromTheirNeighbours) {
  // A third quad above the first, sharing its top edge (vertices 3 and 2), whose far corners
  // repeat the near corners' uvs: all four uvs lie on v = 1, zero UV area, so both its
  // triangles may group with any. They join the groups around 3 and 2 through the shared edge
  // and take the first quad's frame there; their far corners reach no usable face and keep
  // MikkTSpace's default (1, 0, 0), −1, flagged as not derived.
  Strip s;
  s.p.push_back({0, 2, 0}), s.p.push_back({1, 2, 0});
  s.n.resize(8, Vec3<float>(0, 0, 1));
  s.uv.push_back({0, 1}), s.uv.push_back({1, 1});
  s.faces.push_back({3, 2, 7, 6});
  const MikkTSpaceResult r = mikktspace({s.p, s.n, s.uv, s.faces});
  ASSERT_TRUE(r.ok()) << r.error;
  for (int k = 0; k < 2; ++k) {  // at vertices 3 and 2
    const CornerTangent& c = r.corners[8 + std::size_t(k)];
    EXPECT_TRUE(c.derived) << k;
    EXPECT_EQ(c.tangent, r.corners[std::size_t(3 - k)].tangent) << k;
    EXPECT_EQ(c.sign, 1) << k;
  }
  for (int k = 2; k < 4; ++k) {  // at vertices 7 and 6
    const CornerTangent& c = r.corners[8 + std::size_t(k)];
    EXPECT_FALSE(c.derived) << k;
    EXPECT_EQ(c.tangent, Vec3<float>(1, 0, 0)) << k;
    EXPECT_EQ(c.sign, -1) << k;
  }
}

TEST(MikkTSpace, ADegenerateTriangleCopiesTheFirstGoodCornerOfItsVertex) {
  Strip s;
  s.faces.push_back({1, 1, 2, -1});  // two equal positions: degenerate
  const MikkTSpaceResult r = mikktspace({s.p, s.n, s.uv, s.faces});
  ASSERT_TRUE(r.ok());
  // Vertex 1's first good corner is the first quad's corner 1; vertex 2's is its corner 2.
  EXPECT_EQ(r.corners[8].tangent, r.corners[1].tangent);
  EXPECT_EQ(r.corners[8].sign, r.corners[1].sign);
  EXPECT_EQ(r.corners[10].tangent, r.corners[2].tangent);
  EXPECT_EQ(r.corners[10].sign, 1);
}

TEST(MikkTSpace, AHugeFanNeedsNoDeepRecursion) {
  // One vertex shared by 200,000 triangles: the reference recurses once per triangle around it.
  const int n = 200000;
  std::vector<Vec3<float>> p{{0, 0, 0}};
  std::vector<Vec2<float>> uv{{0.5f, 0.5f}};
  std::vector<std::array<int, 4>> faces;
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    p.emplace_back(float(std::cos(a)), float(std::sin(a)), 0);
    uv.emplace_back(float(0.5 + 0.5 * std::cos(a)), float(0.5 + 0.5 * std::sin(a)));
    if (i > 0) faces.push_back({0, i, i + 1, -1});
  }
  const std::vector<Vec3<float>> nr(p.size(), Vec3<float>(0, 0, 1));
  const MikkTSpaceResult r = mikktspace({p, nr, uv, faces});
  ASSERT_TRUE(r.ok());
  for (std::size_t f = 0; f < faces.size(); f += 997) {
    EXPECT_LT(angle(r.corners[3 * f].tangent, Vec3<float>(1, 0, 0)), 1e-4) << f;
    EXPECT_EQ(r.corners[3 * f].sign, 1);
  }
}

TEST(MikkTSpace, TheDirectionGridFindsWhatComparingEveryPairFinds) {
  // A closed fan whose UVs wind twice around the centre: triangle i and its geometric opposite
  // i + N/2 have the same uvs and negated positions, so their tangent directions are exactly
  // opposite, and (as float rounds each unit vector's length) some of those pairs have a dot
  // product of exactly −1: each such face leaves its opposite out of its subgroup.
  const int n = 120;
  std::vector<Vec3<float>> p{{0, 0, 0}};
  std::vector<Vec2<float>> uv{{0.5f, 0.5f}};
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i % (n / 2)) / n;
    const float sx = i < n / 2 ? 1.0f : -1.0f;
    p.emplace_back(sx * float(std::cos(a)), sx * float(std::sin(a)), 0);
    uv.emplace_back(float(0.5 + 0.4 * std::cos(2 * a)), float(0.5 + 0.4 * std::sin(2 * a)));
  }
  std::vector<std::array<int, 4>> faces;
  for (int i = 0; i < n; ++i)
    faces.push_back({0, 1 + i, 1 + (i + 1) % n, -1});
  const std::vector<Vec3<float>> nr(p.size(), Vec3<float>(0, 0, 1));
  const MikkTSpaceResult all_pairs = detail::mikktspace({p, nr, uv, faces}, 1 << 30);
  const MikkTSpaceResult grid = detail::mikktspace({p, nr, uv, faces}, 0);
  ASSERT_TRUE(all_pairs.ok() && grid.ok());
  std::vector<Vec3<float>> centre;
  for (std::size_t c = 0; c < grid.corners.size(); ++c) {
    EXPECT_EQ(grid.corners[c].tangent, all_pairs.corners[c].tangent) << c;
    EXPECT_EQ(grid.corners[c].sign, all_pairs.corners[c].sign) << c;
    if (c % 3 == 0 &&
        std::find(centre.begin(), centre.end(), grid.corners[c].tangent) == centre.end())
      centre.push_back(grid.corners[c].tangent);
  }
  EXPECT_GT(centre.size(), 1u) << "no face left another out: the case tests nothing";
}

TEST(MikkTSpace, TinyCoordinatesGiveFiniteTangents) {
  // Positions near 1e-25 with uvs near 1e12: the faces' directions are fine (|x_u| ≈ 1e-37 is
  // not, but os = Δv·Δp ≈ 1e-13 is), while the edges' squared lengths underflow, where the
  // reference's normalisation divides by zero. The result is finite.
  Strip s;
  for (auto& p : s.p)
    p *= 1e-25f;
  for (auto& t : s.uv)
    t *= 1e12f;
  const MikkTSpaceResult r = mikktspace({s.p, s.n, s.uv, s.faces});
  ASSERT_TRUE(r.ok());
  for (const CornerTangent& c : r.corners)
    EXPECT_TRUE(c.tangent.allFinite() && (c.sign == 1 || c.sign == -1));
}

TEST(MikkTSpace, BadInputIsAnErrorNotACrash) {
  Strip s;
  s.faces.push_back({0, 1, 99, -1});
  MikkTSpaceResult r = mikktspace({s.p, s.n, s.uv, s.faces});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("face 2: vertex index 99 out of range"), std::string::npos) << r.error;
  EXPECT_TRUE(r.corners.empty());
  s = Strip{};
  s.uv[3](1) = std::numeric_limits<float>::quiet_NaN();
  r = mikktspace({s.p, s.n, s.uv, s.faces});
  EXPECT_NE(r.error.find("vertex 3: non-finite"), std::string::npos) << r.error;
  s = Strip{};
  s.n.pop_back();
  EXPECT_FALSE(mikktspace({s.p, s.n, s.uv, s.faces}).ok());
  // A face that is neither a triangle nor a quad is skipped, as MikkTSpace skips it.
  s = Strip{};
  s.faces.insert(s.faces.begin(), {-1, -1, -1, -1});
  r = mikktspace({s.p, s.n, s.uv, s.faces});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.corners.size(), 8u);
  EXPECT_EQ(r.corners[4].sign, -1);  // the mirrored quad's, now second
  // The Mesh entry point: without uvs, MikkTSpace's default at every corner, flagged; a bad
  // mesh is validate()'s error.
  Mesh m;
  m.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  r = mikktspace_tangents(m);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.corners.size(), 3u);
  for (const CornerTangent& c : r.corners)
    EXPECT_TRUE(!c.derived && c.tangent == Vec3<float>(1, 0, 0) && c.sign == -1);
  m.triangles = {{0, 1, 3}};
  EXPECT_EQ(mikktspace_tangents(m).error, "face 0: vertex index 3 out of range (3 vertices)");
}

TEST(MikkTSpace, TheVertexSplitGivesEachCornerItsTangent) {
  const Strip s;
  Mesh m;
  for (std::size_t v = 0; v < s.p.size(); ++v) {
    m.positions.push_back(s.p[v].cast<double>());
    m.normals.push_back(s.n[v].cast<double>());
    m.uvs.push_back(s.uv[v].cast<double>());
  }
  m.faces = s.faces;
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  m.triangle_faces = {0, 0, 1, 1};
  const MikkTSpaceResult r = mikktspace_tangents(m);
  ASSERT_TRUE(r.ok()) << r.error;
  std::vector<Vec4<double>> vt;
  const Mesh split = split_by_corner_tangents(m, r.corners, vt);
  ASSERT_EQ(vt.size(), split.vertex_count());
  EXPECT_EQ(split.vertex_count(), 8u);  // vertices 1 and 2 split in two, the others not
  for (std::size_t t = 0; t < split.triangles.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = split.triangles[t][k];
      const CornerTangent& c = r.corners[3 * t + k];
      EXPECT_EQ(vt[std::size_t(v)], Vec4<double>(c.tangent(0), c.tangent(1), c.tangent(2), c.sign));
      EXPECT_EQ(split.positions[std::size_t(v)], m.positions[std::size_t(m.triangles[t][k])]);
    }
}

}  // namespace
}  // namespace dgtex

namespace dgtex {
namespace {

/// The glTF handedness convention, from the glTF 2.0 specification: a normal texture's +Y is
/// up in the image, and bitangent = w · normal × tangent.xyz. Up in the image is −t, which is
/// +v in dgtex's uvs (v = 1 − t), so w must make the bitangent run along +v: MikkTSpace's sign
/// computed with v up, unchanged. (The one sample asset in assimp-testmodels with TANGENT,
/// AnimatedMorphCube, has no uvs, so no file can settle it here.) A quad written as glTF by
/// the tangents path and read back: its TANGENT frame's bitangent points up the image.
TEST(MikkTSpaceGltf, TheBitangentPointsUpTheImage) {
  for (const bool mirrored : {false, true}) {
    Mesh m;
    m.positions = {Vec3<double>(0, 0, 0), Vec3<double>(2, 0, 0), Vec3<double>(2, 1, 0),
                   Vec3<double>(0, 1, 0)};
    m.normals.assign(4, Vec3<double>(0, 0, 1));
    const double u0 = mirrored ? 1 : 0, u1 = mirrored ? 0 : 1;
    m.uvs = {Vec2<double>(u0, 0), Vec2<double>(u1, 0), Vec2<double>(u1, 1), Vec2<double>(u0, 1)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    const MikkTSpaceResult r = mikktspace_tangents(m);
    ASSERT_TRUE(r.ok()) << r.error;
    std::vector<Vec4<double>> vt;
    const Mesh split = split_by_corner_tangents(m, r.corners, vt);
    const std::string path = ::testing::TempDir() + "/quad-tangents.gltf";
    ASSERT_EQ(save_gltf(split, vt, path), "");
    const MeshLoad l = load_mesh(path);
    ASSERT_TRUE(l.ok()) << l.error;
    ASSERT_EQ(l.mesh.file_tangents.size(), 4u);
    for (std::size_t v = 0; v < 4; ++v) {
      const Vec4<double>& t = l.mesh.file_tangents[v];
      const Vec3<double> b = t(3) * l.mesh.normals[v].cross(Vec3<double>(t.head<3>()));
      // The image's up (−t = +v) is +y on this quad; its right (+u) is ±x.
      EXPECT_LT((b - Vec3<double>(0, 1, 0)).norm(), 1e-6) << mirrored << " " << v;
      EXPECT_LT((t.head<3>() - Vec3<double>(mirrored ? -1 : 1, 0, 0)).norm(), 1e-6);
      EXPECT_EQ(t(3), mirrored ? -1 : 1);
    }
  }
}

}  // namespace
}  // namespace dgtex

namespace dgtex {
namespace {

/// The seed's §2 method against MikkTSpace where both answer the same question: corners of
/// vertices that MikkTSpace does not split (one UV orientation around them) and that both
/// methods derive from faces. There the two differ only by how the faces are averaged: both
/// average unit directions with corner-angle weights, MikkTSpace projecting each face's
/// direction ⊥ the normal first, the seed correcting the mean.
TEST_P(MikkTSpaceReference, TheSeedMethodAgreesWhereNoVertexIsSplit) {
  const Case c = GetParam();
  if (!std::ifstream(c.obj)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const MeshLoad l = load_obj(c.obj);
  ASSERT_TRUE(l.ok()) << l.error;
  const MikkTSpaceResult r = mikktspace_tangents(l.mesh);
  ASSERT_TRUE(r.ok());
  const std::vector<VertexTangent> seed = vertex_tangents(l.mesh);
  // A vertex is split if its corners carry different MikkTSpace tangents or signs.
  std::vector<int> first(l.mesh.vertex_count(), -1);
  std::vector<bool> split(l.mesh.vertex_count(), false);
  for (std::size_t k = 0; k < r.corners.size(); ++k) {
    const auto v = std::size_t(l.mesh.triangles[k / 3][k % 3]);
    if (first[v] < 0) first[v] = int(k);
    const CornerTangent& a = r.corners[std::size_t(first[v])];
    split[v] = split[v] || !(a.tangent == r.corners[k].tangent && a.sign == r.corners[k].sign);
  }
  std::vector<double> angles;
  std::size_t same_sign = 0;
  for (std::size_t v = 0; v < l.mesh.vertex_count(); ++v) {
    if (first[v] < 0 || split[v] || seed[v].fallback) continue;
    const CornerTangent& m = r.corners[std::size_t(first[v])];
    if (!m.derived) continue;
    same_sign += seed[v].sign == m.sign;
    angles.push_back(angle(seed[v].dpdu.normalized().cast<float>(), m.tangent) * 180 /
                     std::numbers::pi);
  }
  if (angles.empty()) {  // WusonOBJ: one uv for every corner, so no corner is derived
    EXPECT_TRUE(std::none_of(r.corners.begin(), r.corners.end(),
                             [](const CornerTangent& t) { return t.derived; }));
    return;
  }
  std::sort(angles.begin(), angles.end());
  double mean = 0;
  for (double a : angles)
    mean += a / double(angles.size());
  const double p95 = angles[angles.size() * 95 / 100];
  RecordProperty("mean_deg", std::to_string(mean));
  RecordProperty("p95_deg", std::to_string(p95));
  RecordProperty("vertices", std::to_string(angles.size()));
  // MikkTSpace's sign is the UV orientation alone; the seed's is taken about the vertex normal,
  // so the two part where a normal points against its faces' winding (4 vertices of duck).
  EXPECT_GE(double(same_sign), 0.995 * double(angles.size())) << c.name;
  EXPECT_LT(mean, 0.5) << c.name;
  EXPECT_LT(p95, 1.0) << c.name;
}

}  // namespace
}  // namespace dgtex
