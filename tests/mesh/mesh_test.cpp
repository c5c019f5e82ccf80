// Meshes (§2, §3) against analytic ground truth: meshes tessellated from the foundation's
// parametric surfaces (exact positions, normals and uvs at the vertices), regular and jittered,
// at three resolutions. Tangents against the surface's x_u, x_v (exact for an affine plane);
// curvatures against the Neighborhood's κ1, κ2, H, K, with the convergence order measured.
// Real meshes from Debian's assimp-testmodels load and give finite results; malformed files
// give errors naming the file.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <functional>
#include <iterator>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/curvature.hpp"
#include "dgtex/mesh/tangents.hpp"
#include "dgtex/mesh/tessellate.hpp"
#include "support/curvature_checks.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

/// The library's tessellate with positional options, for brevity.
template <class Surface>
Mesh grid(const Surface& s, int nu, int nv, double jitter = 0, unsigned seed = 1, double v_lo = 0,
          double v_hi = 1, bool periodic_u = true, bool periodic_v = false) {
  TessellateOptions o;
  o.jitter = jitter, o.seed = seed, o.v_lo = v_lo, o.v_hi = v_hi;
  o.periodic_u = periodic_u, o.periodic_v = periodic_v;
  return tessellate(s, nu, nv, o);
}

TEST(MeshTangents, ExactOnAnAffinePlane) {
  const Plane<double> plane{Vec3<double>(1, 2, 3), Vec3<double>(2, 0.5, -1),
                            Vec3<double>(-0.3, 1.5, 0.4)};
  const Mesh m = grid(plane, 7, 5, 0.6, 1, 0, 1, /*periodic_u=*/false);
  const auto t = vertex_tangents(m);
  for (std::size_t v = 0; v < t.size(); ++v) {
    ASSERT_FALSE(t[v].fallback);
    ASSERT_LT((t[v].dpdu - plane.edge_u).norm(), 1e-12);
    ASSERT_LT((t[v].dpdv - plane.edge_v).norm(), 1e-12);
    ASSERT_EQ(t[v].sign, 1);
  }
  // Mirrored UVs (u → 1 − u): x_u flips, and the handedness sign says so.
  Mesh mirrored = m;
  for (auto& uv : mirrored.uvs)
    uv(0) = 1 - uv(0);
  const auto tm = vertex_tangents(mirrored);
  ASSERT_LT((tm[3].dpdu + plane.edge_u).norm(), 1e-12);
  ASSERT_EQ(tm[3].sign, -1);
  ASSERT_EQ(mikktspace_layout(tm[3])(3), -1);
}

TEST(MeshTangents, VerticesAverageFaceTangentsByCornerAngle) {
  // A fan of four coplanar triangles around vertex 0 with UVs that are not one affine map, so
  // each face has its own x_u, x_v: the vertex gets their average weighted by its corner angles
  // (computed here with acos), and the correction leaves in-plane tangents as they are.
  Mesh m;
  m.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0.3, 1.2, 0),
                 Vec3<double>(-0.8, 0.4, 0), Vec3<double>(-0.2, -0.9, 0)};
  m.uvs = {Vec2<double>(0.5, 0.5), Vec2<double>(0.9, 0.45), Vec2<double>(0.55, 0.95),
           Vec2<double>(0.1, 0.6), Vec2<double>(0.45, 0.05)};
  m.normals.assign(5, Vec3<double>(0, 0, 1));
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  // The mean of the faces' unit directions gives the direction, the mean of their lengths the
  // length, both weighted by the corner angle.
  Mat23<double> directions = Mat23<double>::Zero();
  Vec2<double> lengths = Vec2<double>::Zero();
  double total = 0;
  for (const auto& t : m.triangles) {
    const Vec3<double> p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
    const Vec2<double> uv[3] = {m.uvs[t[0]], m.uvs[t[1]], m.uvs[t[2]]};
    const FaceTangents f = face_tangents(p, uv);
    ASSERT_EQ(f.status, Status::ok);
    const double angle =
        std::acos((p[1] - p[0]).normalized().dot((p[2] - p[0]).normalized()));  // at vertex 0
    directions.row(0) += angle * f.dpduv.row(0).normalized();
    directions.row(1) += angle * f.dpduv.row(1).normalized();
    lengths += angle * Vec2<double>(f.dpduv.row(0).norm(), f.dpduv.row(1).norm());
    total += angle;
  }
  const VertexTangent v = vertex_tangents(m)[0];
  EXPECT_NEAR(total, 2 * std::numbers::pi, 1e-12);
  EXPECT_LT((v.dpdu - directions.row(0).normalized() * lengths(0) / total).norm(), 1e-12);
  EXPECT_LT((v.dpdv - directions.row(1).normalized() * lengths(1) / total).norm(), 1e-12);
}

TEST(MeshTangents, CorrectionKeepsLengthAlongTheTangent) {
  // On a curved surface the averaged tangents are corrected to ⊥ n with t′·t = |t|² preserved,
  // and converge to the exact x_u at first order (formulas.md [2-curved]: a triangle's tangent is
  // a first-order estimate).
  const Torus<double> torus;
  double previous = 1;
  for (int res : {24, 48, 96}) {
    const Mesh m = grid(torus, res * 3, res);
    const auto t = vertex_tangents(m);
    double worst_angle = 0, worst_len = 0;
    for (std::size_t v = 0; v < t.size(); ++v) {
      const Neighborhood<double> nb = neighborhood(torus, m.uvs[v](0), m.uvs[v](1));
      ASSERT_NEAR(t[v].dpdu.dot(m.normals[v]), 0, 1e-9);
      ASSERT_NEAR(t[v].dpdv.dot(m.normals[v]), 0, 1e-9);
      const Vec3<double> exact = nb.tangents.row(0);
      worst_angle = std::max(
          worst_angle, std::acos(std::min(1.0, t[v].dpdu.normalized().dot(exact.normalized()))));
      worst_len = std::max(worst_len, std::abs(t[v].dpdu.norm() / exact.norm() - 1));
    }
    EXPECT_LT(worst_angle, previous / 1.7);  // first order: ×2 per doubling (≥ ×1.7 asserted)
    EXPECT_LT(worst_len, 0.05);
    previous = worst_angle;
  }
  EXPECT_LT(previous, 0.02);
}

TEST(MeshTangents, DegenerateUVsFallBackWithoutNaN) {
  Mesh m;
  m.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0)};
  m.normals = {Vec3<double>(0, 0, 1), Vec3<double>(0, 0, 1), Vec3<double>(0, 0, 1)};
  m.uvs = {Vec2<double>(0, 0), Vec2<double>(1, 1), Vec2<double>(2, 2)};  // collinear
  m.triangles = {{0, 1, 2}};
  const auto t = vertex_tangents(m);
  for (const auto& v : t) {
    EXPECT_TRUE(v.fallback);
    EXPECT_TRUE(v.dpdu.allFinite() && v.dpdv.allFinite());
    EXPECT_NEAR(v.dpdu.dot(Vec3<double>(0, 0, 1)), 0, 1e-15);
    EXPECT_NEAR(v.dpdu.norm(), 1, 1e-15);
  }
  m.uvs.clear();  // no UVs at all
  for (const auto& v : vertex_tangents(m))
    EXPECT_TRUE(v.fallback);
}

/// Errors of a mesh's tangents and curvatures against the exact surface, over the interior
/// vertices (`interior_only`: a non-periodic grid's boundary vertices see half a ring, where
/// both estimators are one-sided by construction).
struct MeshErrors {
  double tangent_rms = 0, tangent_max = 0;  ///< radians, the direction of x_u
  int tangent_fallbacks = 0;
  double k1_rms = 0, k2_rms = 0, h_rms = 0, k_rms = 0;
  double k1_max = 0, k2_max = 0, h_max = 0, k_max = 0;
};

double angle(const Vec3<double>& a, const Vec3<double>& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));  // no acos floor at 1e-8
}

template <class Surface>
MeshErrors mesh_errors(const Surface& s, const Mesh& m, bool interior_only = false, int nu = 0,
                       int nv = 0) {
  const auto t = vertex_tangents(m);
  const auto c = vertex_curvatures(m);
  MeshErrors e;
  int n = 0;
  for (std::size_t v = 0; v < c.size(); ++v) {
    const int i = int(v) % (nu + 1), j = int(v) / (nu + 1);
    if (interior_only && (i == 0 || i == nu || j == 0 || j == nv)) continue;
    EXPECT_TRUE(c[v].valid);
    e.tangent_fallbacks += t[v].fallback ? 1 : 0;
    const Neighborhood<double> nb = neighborhood(s, m.uvs[v](0), m.uvs[v](1));
    const double a = angle(t[v].dpdu, nb.tangents.row(0));
    e.tangent_rms += a * a, e.tangent_max = std::max(e.tangent_max, a);
    const double d[4] = {c[v].kappa1 - nb.kappa1, c[v].kappa2 - nb.kappa2,
                         c[v].mean - nb.mean_curvature, c[v].gaussian - nb.gaussian_curvature};
    double* rms[4] = {&e.k1_rms, &e.k2_rms, &e.h_rms, &e.k_rms};
    double* mx[4] = {&e.k1_max, &e.k2_max, &e.h_max, &e.k_max};
    for (int k = 0; k < 4; ++k)
      *rms[k] += d[k] * d[k], *mx[k] = std::max(*mx[k], std::abs(d[k]));
    ++n;
  }
  for (double* r : {&e.tangent_rms, &e.k1_rms, &e.k2_rms, &e.h_rms, &e.k_rms})
    *r = std::sqrt(*r / n);
  return e;
}

TEST(MeshCurvature, TorusConvergesAtSecondOrder) {
  // The issue's reference for a correct Rusinkiewicz estimator on a torus R = 3, r = 1:
  // "k1" RMS ≈ 3e-3 / 8e-4 / 2e-4 at 48×16 / 96×32 / 192×64 vertices. That "k1" is the tube
  // curvature |1/r| (the larger in the convex-positive convention); with this library's
  // outward torus normal and κ > 0 towards n it is κ2 = −1/r, and κ1 is the around-the-axis
  // curvature −cos ψ/(R + r cos ψ). bench/reference/rusinkiewicz_torus.py, an independent
  // numpy estimator in trimesh2's structure, measures the same two errors (tube 2.8e-3,
  // around 9.1e-3 at 48×16).
  const Torus<double> torus{3, 1};
  std::vector<MeshErrors> errs;
  for (int res : {16, 32, 64})
    errs.push_back(mesh_errors(torus, grid(torus, 3 * res, res, 0, 1, 0, 1, true, true)));
  for (const auto& e : errs)
    std::printf("torus κ1 (around) RMS %.2e  κ2 (tube) %.2e  H %.2e  K %.2e\n", e.k1_rms, e.k2_rms,
                e.h_rms, e.k_rms);
  const double reference_tube[] = {3e-3, 8e-4, 2e-4};
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(errs[k].k2_rms, reference_tube[k]) << "resolution " << k;
  EXPECT_LT(errs[0].k1_rms, 1e-2);  // around the axis: 8.9e-3 / 2.2e-3 / 5.6e-4
  EXPECT_LT(errs[1].k1_rms, 2.5e-3);
  EXPECT_LT(errs[2].k1_rms, 6.5e-4);
  for (int k = 0; k < 2; ++k) {  // order 2: ×4 per doubling (≥ ×3 asserted)
    EXPECT_GT(errs[k].k1_rms / errs[k + 1].k1_rms, 3);
    EXPECT_GT(errs[k].k2_rms / errs[k + 1].k2_rms, 3);
  }
}

// The faces' contributions are computed in parallel and each vertex adds its corners in corner
// order: one thread and two give the same bits (on a real mesh with seams and a torus).
TEST(MeshCurvature, TheSameBitsOnOneThreadAndOnTwo) {
  const Torus<double> torus{3, 1};
  const MeshLoad spider = load_mesh("/usr/share/assimp/models/OBJ/spider.obj");
  ASSERT_TRUE(spider.ok()) << spider.error;
  for (const Mesh& m : {grid(torus, 192, 64, 0, 1, 0, 1, true, true), spider.mesh}) {
    std::vector<VertexCurvature> one, two;
    tbb::task_arena(1).execute([&] { one = vertex_curvatures(m); });
    tbb::task_arena(2).execute([&] { two = vertex_curvatures(m); });
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t v = 0; v < one.size(); ++v) {
      ASSERT_EQ(one[v].valid, two[v].valid) << v;
      if (!one[v].valid) continue;
      ASSERT_EQ(one[v].kappa1, two[v].kappa1) << v;
      ASSERT_EQ(one[v].kappa2, two[v].kappa2) << v;
      ASSERT_EQ(one[v].direction1, two[v].direction1) << v;
    }
  }
}

TEST(MeshCurvature, SphereCylinderAndBezierPatch) {
  const auto sphere =
      mesh_errors(Sphere<double>{2}, grid(Sphere<double>{2}, 64, 32, 0, 1, 0.1, 0.9));
  EXPECT_LT(sphere.k1_rms, 2e-3);  // κ = −1/2 everywhere
  const auto cyl =
      mesh_errors(Cylinder<double>{1, 2}, grid(Cylinder<double>{1, 2}, 64, 8, 0, 1, 0.2, 0.8));
  EXPECT_LT(cyl.k2_rms, 2e-3);
  // Jittered vertices: still convergent, at first order.
  const Torus<double> torus{3, 1};
  const auto coarse = mesh_errors(torus, grid(torus, 96, 32, 0.5, 7, 0, 1, true, true));
  const auto fine = mesh_errors(torus, grid(torus, 192, 64, 0.5, 7, 0, 1, true, true));
  EXPECT_GT(coarse.k1_rms / fine.k1_rms, 1.6);
  EXPECT_LT(fine.k1_rms, 0.05);
}

TEST(MeshAccuracy, FourSurfacesThreeResolutionsRegularAndJittered) {
  // The convergence table of docs/mesh.md: sphere (away from the poles), cylinder, torus and the
  // bicubic Bézier patch at 3 resolutions, on regular grids and with interior vertices jittered
  // by up to ±25% of the spacing, from exact vertex normals. Asserted, from the measured table
  // with margin: exact where the estimators are exact (the sphere's curvature — every edge has
  // Δn = Δx/R —, the cylinder's tangents, its curvature on the regular grid); otherwise RMS
  // errors that fall at second order for curvature on regular grids (×4 per doubling, > ×3
  // asserted) and at first order elsewhere (×4 over two doublings, > ×2.5 asserted). Maxima on
  // jittered meshes converge more slowly (the worst of more random triangles) and are bounded.
  struct Case {
    const char* name;
    std::function<Mesh(int, double)> mesh;
    std::function<MeshErrors(const Mesh&, int)> errors;
    int base;  // nv at the coarsest resolution; nu = aspect · nv
    int aspect;
    bool exact_tangents, exact_tangents_regular, exact_curvature, exact_curvature_jittered;
  };
  const Sphere<double> sphere{2};
  const Cylinder<double> cylinder{1, 2};
  const Torus<double> torus{3, 1};
  const BezierPatch<double> patch = BezierPatch<double>::example();
  const Case cases[] = {
      {"sphere", [&](int r, double j) { return grid(sphere, 2 * r, r, j, 3, 0.1, 0.9); },
       [&](const Mesh& m, int r) { return mesh_errors(sphere, m, true, 2 * r, r); }, 16, 2, false,
       true, true, true},
      {"cylinder", [&](int r, double j) { return grid(cylinder, 2 * r, r, j, 4, 0, 1); },
       [&](const Mesh& m, int r) { return mesh_errors(cylinder, m, true, 2 * r, r); }, 8, 2, true,
       true, true, false},
      {"torus", [&](int r, double j) { return grid(torus, 3 * r, r, j, 5, 0, 1, true, true); },
       [&](const Mesh& m, int r) { return mesh_errors(torus, m, false, 3 * r, r); }, 16, 3, false,
       false, false, false},
      {"bezier", [&](int r, double j) { return grid(patch, r, r, j, 6, 0, 1, false, false); },
       [&](const Mesh& m, int r) { return mesh_errors(patch, m, true, r, r); }, 16, 1, false, false,
       false, false},
  };
  std::printf(
      "| surface | vertices | grid | x_u angle RMS / max | κ1 RMS / max | κ2 RMS / max | "
      "H RMS / max | K RMS / max |\n|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases)
    for (const double jitter : {0.0, 0.5}) {
      std::vector<MeshErrors> e;
      for (int r : {c.base, 2 * c.base, 4 * c.base})
        e.push_back(c.errors(c.mesh(r, jitter), r));
      for (int k = 0; k < 3; ++k)
        std::printf(
            "| %s | %s | %d×%d | %.1e / %.1e | %.1e / %.1e | %.1e / %.1e | %.1e / %.1e | "
            "%.1e / %.1e |\n",
            c.name, jitter > 0 ? "jittered" : "regular", c.aspect * (c.base << k) + 1,
            (c.base << k) + 1, e[k].tangent_rms, e[k].tangent_max, e[k].k1_rms, e[k].k1_max,
            e[k].k2_rms, e[k].k2_max, e[k].h_rms, e[k].h_max, e[k].k_rms, e[k].k_max);
      SCOPED_TRACE(std::string(c.name) + (jitter > 0 ? " jittered" : " regular"));
      for (const MeshErrors& x : e)
        EXPECT_EQ(x.tangent_fallbacks, 0);
      // The sphere's regular grid: each vertex's faces are mirror images across the meridian,
      // so their unit directions average to the exact one.
      if (c.exact_tangents || (jitter == 0 && c.exact_tangents_regular)) {
        EXPECT_LT(e[2].tangent_max, 1e-9);
      } else {
        EXPECT_GT(e[0].tangent_rms / e[2].tangent_rms, 2.5);
        EXPECT_LT(e[2].tangent_max, 0.05);
      }
      if (jitter > 0 ? c.exact_curvature_jittered : c.exact_curvature) {
        for (double x : {e[2].k1_max, e[2].k2_max, e[2].h_max, e[2].k_max})
          EXPECT_LT(x, 1e-9);
        continue;
      }
      if (jitter == 0) {
        for (int k = 0; k < 2; ++k)
          for (double ratio : {e[k].k1_rms / e[k + 1].k1_rms, e[k].k2_rms / e[k + 1].k2_rms,
                               e[k].h_rms / e[k + 1].h_rms, e[k].k_rms / e[k + 1].k_rms})
            EXPECT_GT(ratio, 3.0);
      } else {
        for (double ratio : {e[0].k1_rms / e[2].k1_rms, e[0].k2_rms / e[2].k2_rms,
                             e[0].h_rms / e[2].h_rms, e[0].k_rms / e[2].k_rms})
          EXPECT_GT(ratio, 2.5);
      }
      EXPECT_LT(e[2].h_max, jitter > 0 ? 0.05 : 0.005);
    }
}

TEST(MeshLoading, RealMeshesLoadWithFiniteTangentsAndCurvatures) {
  const std::string spider = "/usr/share/assimp/models/OBJ/spider.obj";
  if (!std::ifstream(spider)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const MeshLoad l = load_obj(spider);
  ASSERT_TRUE(l.ok()) << l.error;
  EXPECT_GT(l.mesh.triangles.size(), 1000u);
  EXPECT_EQ(validate(l.mesh), "");
  int fallbacks = 0;
  for (const auto& t : vertex_tangents(l.mesh)) {
    ASSERT_TRUE(t.dpdu.allFinite() && t.dpdv.allFinite());
    fallbacks += t.fallback;
  }
  for (const auto& c : vertex_curvatures(l.mesh))
    ASSERT_TRUE(std::isfinite(c.kappa1));
  std::printf("spider.obj: %zu vertices, %zu triangles, %d fallback tangents\n",
              l.mesh.vertex_count(), l.mesh.triangles.size(), fallbacks);
}

TEST(MeshLoading, AMaterialLibraryThatIsNotAFileIsRefusedBeforeItIsRead) {
  // A link to /dev/zero as the mtllib kept tinyobjloader reading for 39 s, then bad_alloc.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mtl-dev";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "zero.mtl");
  std::filesystem::create_symlink("/dev/zero", dir / "zero.mtl");
  std::ofstream(dir / "z.obj") << "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const MeshLoad z = load_obj((dir / "z.obj").string());
  EXPECT_NE(z.error.find("z.obj:1: mtllib zero.mtl: not a regular file"), std::string::npos)
      << z.error;
  std::filesystem::create_directories(dir / "lib.mtl");
  std::ofstream(dir / "d.obj") << "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_NE(load_obj((dir / "d.obj").string()).error.find("not a regular file"), std::string::npos);
  // A missing library is tinyobjloader's warning, not an error: the mesh loads.
  std::ofstream(dir / "m.obj") << "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_TRUE(load_obj((dir / "m.obj").string()).ok());
}

TEST(MeshLoading, MalformedFilesNameTheFile) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const MeshLoad missing = load_obj(dir + "/absent.obj");
  EXPECT_NE(missing.error.find("absent.obj"), std::string::npos);
  const MeshLoad empty = load_obj(write("empty.obj", ""));
  EXPECT_NE(empty.error.find("empty.obj"), std::string::npos);
  const MeshLoad range = load_obj(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"));
  EXPECT_FALSE(range.ok());
  EXPECT_NE(range.error.find("range.obj"), std::string::npos);
  const MeshLoad nan = load_obj(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_FALSE(nan.ok());
  // Hostile spellings tinyobjloader would read as 0 or wrap (issue #26): tab-separated and
  // indented NaN, hex, an index past int's range, index 0. Each names its line.
  const std::pair<const char*, const char*> hostile[] = {
      {"v\tnan nan nan", "not a finite number"},
      {"   v nan 0 0", "not a finite number"},
      {"v 0x10 0 0", "not a finite number"},
      {"v 1e400 0 0", "not a finite number"},
      {"f 1 2 99999999999999999999", "not a vertex index in range"},
      {"f 1/1 2/x 3", "not a vertex index in range"},
      {"f 0 1 2", "not a vertex index in range"}};
  for (const auto& [text, why] : hostile) {
    const MeshLoad h = load_obj(
        write("hostile.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + text + "\nf 1 2 3\n"));
    EXPECT_NE(h.error.find("hostile.obj:4: " + std::string(why)), std::string::npos)
        << text << " → " << h.error;
  }
  // …while tabs, indentation and a sign are fine where the numbers are.
  const MeshLoad spaced =
      load_obj(write("spaced.obj", "v\t0 0 0\n  v +1 0 0\nv 0\t1 0 # c\n\tf 1 2 -1\n"));
  EXPECT_TRUE(spaced.ok()) << spaced.error;
  const MeshLoad good = load_obj(write(
      "good.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 4/4 3/3\n"));
  ASSERT_TRUE(good.ok()) << good.error;
  EXPECT_EQ(good.mesh.triangles.size(), 2u);  // the quad, fan-triangulated
  EXPECT_EQ(good.mesh.normals.size(), 4u);    // face-weighted normals supplied
  EXPECT_LT((good.mesh.normals[0] - Vec3<double>(0, 0, 1)).norm(), 1e-12);
  // The quad is kept as the file's face, for MikkTSpace; both triangles name it.
  ASSERT_EQ(good.mesh.faces.size(), 1u);
  EXPECT_EQ(good.mesh.faces[0], (std::array<int, 4>{0, 1, 2, 3}));
  EXPECT_EQ(good.mesh.triangle_faces, (std::vector<int>{0, 0}));
  // Repeated vertices in a face are dropped, not fatal; an out-of-range face is.
  Mesh bad = good.mesh;
  bad.triangles.push_back({0, 0, 1});
  EXPECT_NE(validate(bad).find("triangle faces: 2 for 3 triangles"), std::string::npos)
      << validate(bad);
  bad.triangle_faces.push_back(0);
  EXPECT_NE(validate(bad).find("repeated"), std::string::npos);
  bad = good.mesh;
  bad.triangles[1] = {0, 1, 2};
  bad.faces[0] = {0, 1, 3, -1};
  EXPECT_EQ(validate(bad), "triangle 1: vertex 2 is not a corner of face 0");
  bad.faces[0] = {0, 1, 2, 7};
  EXPECT_EQ(validate(bad), "face 0: vertex index 7 out of range (4 vertices)");
}

TEST(MeshLoading, NonManifoldEmptyAndTruncatedInputs) {
  // Three triangles on one edge (non-manifold) and a lone "bow tie" vertex: finite results.
  Mesh fin;
  fin.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0.5, 1, 0),
                   Vec3<double>(0.5, -1, 0.2), Vec3<double>(0.5, 0, 1)};
  fin.uvs = {Vec2<double>(0, 0), Vec2<double>(1, 0), Vec2<double>(0.5, 1), Vec2<double>(0.5, -1),
             Vec2<double>(0.5, 0.5)};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  fin.normals = face_weighted_normals(fin);
  EXPECT_EQ(validate(fin), "");
  for (const auto& t : vertex_tangents(fin))
    EXPECT_TRUE(t.dpdu.allFinite() && t.dpdv.allFinite());
  test::expect_consistent_curvatures(fin, vertex_curvatures(fin));
  // An empty mesh: nothing to compute, nothing to crash on.
  EXPECT_TRUE(vertex_tangents(Mesh{}).empty());
  EXPECT_TRUE(vertex_curvatures(Mesh{}).empty());
  // Truncated files of each format: an error naming the file.
  const Mesh m = grid(Torus<double>{}, 12, 4);
  const std::string dir = ::testing::TempDir();
  for (const std::string ext : {".gltf", ".glb"}) {
    const std::string whole = dir + "/whole" + ext, cut = dir + "/truncated" + ext;
    ASSERT_EQ(save_gltf(m, {}, whole), "");
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const MeshLoad l = load_mesh(cut);
    EXPECT_FALSE(l.ok()) << ext;
    EXPECT_EQ(l.error.rfind(cut, 0), 0u) << l.error;
  }
  const std::string obj = dir + "/truncated.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2";
  const MeshLoad l = load_mesh(obj);
  EXPECT_FALSE(l.ok());
  EXPECT_EQ(l.error.rfind(obj, 0), 0u) << l.error;
}

TEST(MeshLoading, GltfRoundTripKeepsTheTangents) {
  const Torus<double> torus;
  const Mesh m = grid(torus, 24, 8);
  const auto t = vertex_tangents(m);
  std::vector<Vec4<double>> layout;
  for (const auto& v : t)
    layout.push_back(mikktspace_layout(v));
  for (const std::string ext : {".gltf", ".glb"}) {
    const std::string path = ::testing::TempDir() + "/torus" + ext;
    ASSERT_EQ(save_gltf(m, layout, path), "");
    const MeshLoad l = load_mesh(path);
    ASSERT_TRUE(l.ok()) << l.error;
    ASSERT_EQ(l.mesh.vertex_count(), m.vertex_count());
    ASSERT_EQ(l.mesh.triangles, m.triangles);
    ASSERT_EQ(l.mesh.file_tangents.size(), m.vertex_count());
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      ASSERT_LT((l.mesh.positions[v] - m.positions[v]).norm(), 1e-6);
      ASSERT_LT((l.mesh.uvs[v] - m.uvs[v]).norm(), 1e-6);  // t = 1 − v both ways
      ASSERT_LT((l.mesh.file_tangents[v] - layout[v]).norm(), 1e-6);
    }
    // Our tangents of the reloaded mesh match what was written (same UVs, same normals).
    const auto again = vertex_tangents(l.mesh);
    ASSERT_LT((mikktspace_layout(again[5]) - layout[5]).norm(), 1e-5);
  }
  EXPECT_NE(load_mesh(::testing::TempDir() + "/none.gltf").error.find("none.gltf"),
            std::string::npos);
  EXPECT_NE(load_mesh("mesh.stl").error.find("unsupported"), std::string::npos);
}

/// Total area and bounding box: a mesh's shape, whatever its vertex and triangle order.
std::pair<double, Eigen::AlignedBox<double, 3>> shape_of(const Mesh& m) {
  double area = 0;
  Eigen::AlignedBox<double, 3> box;
  for (const auto& t : m.triangles)
    area += 0.5 * (m.positions[std::size_t(t[1])] - m.positions[std::size_t(t[0])])
                      .cross(m.positions[std::size_t(t[2])] - m.positions[std::size_t(t[0])])
                      .norm();
  for (const auto& p : m.positions)
    box.extend(p.transpose());
  return {area, box};
}

TEST(MeshLoading, DracoCompressedGltfIsTheUncompressedMesh) {
  // assimp-testmodels ships 2CylinderEngine both ways: Draco-compressed (quantised positions)
  // and as a plain .glb. Decoded, the compressed one has the other's shape.
  const std::string dir = "/usr/share/assimp/models/glTF2/";
  const std::string draco = dir + "draco/2CylinderEngine.gltf";
  if (!std::ifstream(draco)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const MeshLoad c = load_mesh(draco);
  ASSERT_TRUE(c.ok()) << c.error;
  const MeshLoad u = load_mesh(dir + "2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
  ASSERT_TRUE(u.ok()) << u.error;
  const auto [ca, cbox] = shape_of(c.mesh);
  const auto [ua, ubox] = shape_of(u.mesh);
  const double diagonal = ubox.diagonal().norm();
  EXPECT_LT((cbox.min() - ubox.min()).norm(), 1e-3 * diagonal);
  EXPECT_LT((cbox.max() - ubox.max()).norm(), 1e-3 * diagonal);
  EXPECT_NEAR(ca, ua, 1e-3 * ua);
  EXPECT_NEAR(double(c.mesh.triangles.size()), double(u.mesh.triangles.size()),
              1e-3 * double(u.mesh.triangles.size()));
  EXPECT_EQ(c.mesh.normals.size(), c.mesh.vertex_count());
}

TEST(MeshLoading, GltfTriangleStripsAndFansAreTriangles) {
  // glTF-Asset-Generator's primitive modes: the same quad as a strip (mode 5), a fan (6) and
  // triangles (4), without and with indices. Each gives two triangles wound with the file's
  // normals (the strip's alternating winding undone), covering the same area.
  const std::string dir =
      "/usr/share/assimp/models/glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_";
  if (!std::ifstream(dir + "06.gltf")) GTEST_SKIP() << "assimp-testmodels is not installed";
  const double area = shape_of(load_mesh(dir + "06.gltf").mesh).first;
  for (const char* n : {"04", "05", "11", "12", "06", "13"}) {
    const MeshLoad l = load_mesh(dir + n + ".gltf");
    ASSERT_TRUE(l.ok()) << n << ": " << l.error;
    ASSERT_EQ(l.mesh.triangles.size(), 2u) << n;
    EXPECT_NEAR(shape_of(l.mesh).first, area, 1e-9 * area) << n;
    for (const auto& t : l.mesh.triangles) {
      const Vec3<double> g =
          (l.mesh.positions[std::size_t(t[1])] - l.mesh.positions[std::size_t(t[0])])
              .cross(l.mesh.positions[std::size_t(t[2])] - l.mesh.positions[std::size_t(t[0])]);
      EXPECT_GT(g.dot(l.mesh.normals[std::size_t(t[0])]), 0) << n;
    }
  }
  // Points and lines are not read, and say so.
  EXPECT_NE(load_mesh(dir + "00.gltf").error.find("points and lines are not read"),
            std::string::npos);
}

/// A glTF of one triangle: its accessors' floats (three of VEC3 positions first, then one
/// block per further accessor of `types`) in a .bin beside it, and `rest` — the JSON members
/// after "accessors" (meshes, materials, nodes, …). Returns the .gltf's path.
std::string triangle_gltf(const std::string& name, const std::vector<std::vector<float>>& blocks,
                          const std::vector<std::string>& types, const std::string& rest) {
  const std::string dir = ::testing::TempDir();
  std::ofstream bin(dir + "/" + name + ".bin", std::ios::binary);
  std::ostringstream views, accessors;  // (streams: GCC 12's -Wrestrict misfires on string +)
  std::size_t offset = 0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const std::size_t bytes = blocks[k].size() * sizeof(float);
    bin.write(reinterpret_cast<const char*>(blocks[k].data()), std::streamsize(bytes));
    views << (k ? ", " : "") << R"({"buffer": 0, "byteOffset": )" << offset << R"(, "byteLength": )"
          << bytes << "}";
    accessors << (k ? ", " : "") << R"({"bufferView": )" << k
              << R"(, "componentType": 5126, "count": 3, "type": ")" << types[k] << "\""
              << (k == 0 ? R"(, "min": [0, 0, 0], "max": [1, 1, 0]})" : "}");
    offset += bytes;
  }
  std::ofstream(dir + "/" + name + ".gltf")
      << R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_texture_transform"],
    "buffers": [{"uri": ")"
      << name << R"(.bin", "byteLength": )" << offset << R"(}], "bufferViews": [)" << views.str()
      << R"(], "accessors": [)" << accessors.str() << "], " << rest << "}";
  return dir + "/" + name + ".gltf";
}

const std::vector<float> kTrianglePositions = {0, 0, 0, 1, 0, 0, 0, 1, 0};

/// The triangle with normals (+z) and tangents (+x, w = +1), placed by `nodes` and `scenes`.
std::string node_test_gltf(const std::string& name, const std::string& nodes,
                           const std::string& scenes) {
  return triangle_gltf(
      name, {kTrianglePositions, {0, 0, 1, 0, 0, 1, 0, 0, 1}, {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}},
      {"VEC3", "VEC3", "VEC4"},
      R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TANGENT": 2}}]}],
    "nodes": )" +
          nodes + R"(, "scenes": )" + scenes);
}

// Node transforms (glTF 2.0 §3.7.3): each mesh where its node's world matrix — the product of
// its ancestors' local matrices, a matrix or translation·rotation·scale — puts it; normals by
// the inverse transpose; a mirroring node turns the winding over and the tangents' handedness.
TEST(MeshLoading, GltfNodesPlaceTheirMeshes) {
  // Node 0: T(1, 2, 3) · R(90° about z) · S(2, 1, 1), the mesh; its child 1: a column-major
  // matrix translating by (0, 0, 5), the mesh again; node 2 (a root): scale (−1, 1, 1).
  const double h = std::sqrt(0.5);
  const std::string nodes =
      R"([{"mesh": 0, "children": [1], "translation": [1, 2, 3], "rotation": [0, 0, )" +
      std::to_string(h) + ", " + std::to_string(h) + R"(], "scale": [2, 1, 1]},
          {"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]},
          {"mesh": 0, "scale": [-1, 1, 1]}])";
  const MeshLoad l = load_mesh(node_test_gltf("nodes", nodes, R"([{"nodes": [0, 2]}])"));
  ASSERT_TRUE(l.ok()) << l.error;
  ASSERT_EQ(l.mesh.positions.size(), 9u);
  ASSERT_EQ(l.mesh.triangles.size(), 3u);
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d a = rz * Eigen::Vector3d(2, 1, 1).asDiagonal();
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const Eigen::Vector3d ta(1, 2, 3), tb = ta + a * Eigen::Vector3d(0, 0, 5);
  const Eigen::Vector3d corners[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const struct {
    Eigen::Matrix3d linear;
    Eigen::Vector3d offset;
  } expected[3] = {{a, ta}, {a, tb}, {mirror, Eigen::Vector3d::Zero()}};
  for (int i = 0; i < 3; ++i) {  // instances in the order of a depth-first walk: 0, 1, 2
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d x = expected[i].linear * corners[k] + expected[i].offset;
      EXPECT_NEAR((l.mesh.positions[std::size_t(3 * i + k)].transpose() - x).norm(), 0, 1e-12)
          << "instance " << i << " corner " << k;
      const Eigen::Vector3d n =
          (expected[i].linear.inverse().transpose() * Eigen::Vector3d::UnitZ()).normalized();
      EXPECT_NEAR((l.mesh.normals[std::size_t(3 * i + k)].transpose() - n).norm(), 0, 1e-12);
      const Vec4<double>& t = l.mesh.file_tangents[std::size_t(3 * i + k)];
      EXPECT_NEAR(
          (t.head<3>().transpose() - (expected[i].linear * Eigen::Vector3d::UnitX()).normalized())
              .norm(),
          0, 1e-12);
      EXPECT_EQ(t(3), i == 2 ? -1 : 1);  // the mirror flips the handedness
    }
    // The winding faces the normal, the mirrored instance's too.
    const auto& tri = l.mesh.triangles[std::size_t(i)];
    const Vec3<double> g =
        (l.mesh.positions[std::size_t(tri[1])] - l.mesh.positions[std::size_t(tri[0])])
            .cross(l.mesh.positions[std::size_t(tri[2])] - l.mesh.positions[std::size_t(tri[0])]);
    EXPECT_GT(g.dot(l.mesh.normals[std::size_t(tri[0])]), 0) << "instance " << i;
  }
  // No scenes: every mesh once, where it stands.
  const MeshLoad plain = load_mesh(node_test_gltf("no-scenes", nodes, "[]"));
  ASSERT_TRUE(plain.ok()) << plain.error;
  ASSERT_EQ(plain.mesh.positions.size(), 3u);
  EXPECT_EQ(plain.mesh.positions[1], Vec3<double>(1, 0, 0));
  // A node reached twice (a cycle), a missing node, a singular scale: errors naming them.
  const std::string cycle = R"([{"mesh": 0, "children": [1]}, {"children": [0]}])";
  EXPECT_NE(load_mesh(node_test_gltf("cycle", cycle, R"([{"nodes": [0]}])"))
                .error.find("node 0 is reached twice"),
            std::string::npos);
  EXPECT_NE(load_mesh(node_test_gltf("missing", R"([{"mesh": 0}])", R"([{"nodes": [3]}])"))
                .error.find("node 3 does not exist"),
            std::string::npos);
  EXPECT_NE(load_mesh(node_test_gltf("flat", R"([{"mesh": 0, "scale": [1, 0, 1]}])",
                                     R"([{"nodes": [0]}])"))
                .error.find("singular transform"),
            std::string::npos);
}

/// The triangle with TEXCOORD_0 and TEXCOORD_1 (or only TEXCOORD_0) and one material whose
/// base-colour texture info is `texture_info` (JSON).
std::string texcoord_test_gltf(const std::string& name, const std::string& texture_info,
                               bool second_set = true) {
  return triangle_gltf(
      name, {kTrianglePositions, {0, 0, 1, 0, 0, 1}, {0.25f, 0.5f, 0.75f, 0.5f, 0.25f, 1}},
      {"VEC3", "VEC2", "VEC2"},
      R"("images": [{"uri": "base.png"}], "textures": [{"source": 0}],
    "materials": [{"pbrMetallicRoughness": {"baseColorTexture": )" +
          texture_info + R"(}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1)" +
          (second_set ? R"(, "TEXCOORD_1": 2)" : "") + R"(}, "material": 0}]}])");
}

// A base-colour texture's texCoord (or its KHR_texture_transform's, which overrides it) picks
// the set read as the mesh's (u, v): v = 1 − t as for TEXCOORD_0.
TEST(MeshLoading, GltfTexCoordPicksTheTextureCoordinateSet) {
  const std::vector<Vec2<double>> set0 = {{0, 1}, {1, 1}, {0, 0}},
                                  set1 = {{0.25, 0.5}, {0.75, 0.5}, {0.25, 0}};
  const auto uvs = [](const std::string& path) {
    const MeshLoad l = load_mesh(path);
    EXPECT_TRUE(l.ok()) << l.error;
    return l.mesh.uvs;
  };
  EXPECT_EQ(uvs(texcoord_test_gltf("set0", R"({"index": 0})")), set0);
  EXPECT_EQ(uvs(texcoord_test_gltf("set1", R"({"index": 0, "texCoord": 1})")), set1);
  EXPECT_EQ(
      uvs(texcoord_test_gltf(
          "ext1", R"({"index": 0, "extensions": {"KHR_texture_transform": {"texCoord": 1}}})")),
      set1);
  EXPECT_EQ(
      uvs(texcoord_test_gltf(
          "ext0",
          R"({"index": 0, "texCoord": 1, "extensions": {"KHR_texture_transform": {"texCoord": 0}}})")),
      set0);
  const MeshLoad missing =
      load_mesh(texcoord_test_gltf("missing1", R"({"index": 0, "texCoord": 1})", false));
  EXPECT_NE(missing.error.find("mesh 0 primitive 0: material 0's base-colour texture reads "
                               "TEXCOORD_1, which it does not have"),
            std::string::npos)
      << missing.error;
}

TEST(MeshLoading, GltfThatCannotBeReadSaysWhy) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  // A required extension dgtex does not read: named.
  const std::string webgl =
      "/usr/share/assimp/models/glTF2/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf";
  if (std::ifstream(webgl)) {
    const MeshLoad l = load_mesh(webgl);
    EXPECT_NE(l.error.find("requires the glTF extension KHR_technique_webgl"), std::string::npos)
        << l.error;
  }
  // 20,000 nested extras: refused before tinygltf's recursive parser sees them.
  std::string deep = R"({"asset":{"version":"2.0"},"extras":)";
  deep += std::string(20000, '[') + std::string(20000, ']') + "}";
  const MeshLoad d = load_mesh(write("deep.gltf", deep));
  EXPECT_NE(d.error.find("nested deeper than 128 levels"), std::string::npos) << d.error;
  // A byteOffset near 2^64 must not wrap the bounds check (it read before the buffer).
  const std::string wrap = write("wrap.gltf", R"({"asset":{"version":"2.0"},
    "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews":[{"buffer":0,"byteLength":36}],
    "accessors":[{"bufferView":0,"byteOffset":18446744073709551600,"componentType":5126,"count":3,"type":"VEC3"}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})");
  const MeshLoad w = load_mesh(wrap);
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.error.rfind(wrap, 0), 0u) << w.error;
  // Not a .glb, and a .glb whose JSON chunk claims more than the file holds.
  EXPECT_NE(
      load_mesh(write("text.glb", "hello world, not binary")).error.find("not a glTF 2.0 binary"),
      std::string::npos);
  std::string glb("glTF\x02\0\0\0\x28\0\0\0\xff\0\0\0JSON{}      ", 28);
  EXPECT_NE(load_mesh(write("short.glb", glb)).error.find("runs past the end"), std::string::npos);
}

TEST(MeshLoading, RealGltfFilesLoad) {
  const std::string cube =
      "/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/"
      "AnimatedMorphCube.gltf";
  if (!std::ifstream(cube)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const MeshLoad l = load_mesh(cube);
  ASSERT_TRUE(l.ok()) << l.error;
  EXPECT_FALSE(l.mesh.file_tangents.empty());
  for (const auto& t : vertex_tangents(l.mesh))
    ASSERT_TRUE(t.dpdu.allFinite());
  const MeshLoad clearcoat =
      load_mesh("/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf");
  ASSERT_TRUE(clearcoat.ok()) << clearcoat.error;
  EXPECT_EQ(clearcoat.mesh.triangles.size(), 37116u);
  for (const auto& t : vertex_tangents(clearcoat.mesh))
    ASSERT_TRUE(t.dpdu.allFinite() && t.dpdv.allFinite());
  // Nearly every vertex of a real asset has a curvature, and every one is self-consistent.
  const std::size_t valid =
      test::expect_consistent_curvatures(clearcoat.mesh, vertex_curvatures(clearcoat.mesh));
  EXPECT_GE(valid, clearcoat.mesh.vertex_count() * 99 / 100);
  // glTF 1.0 (CesiumMilkTruck) is not read: a clear error naming the file, no crash.
  const std::string truck = "/usr/share/assimp/models/glTF/CesiumMilkTruck/CesiumMilkTruck.gltf";
  const MeshLoad v1 = load_mesh(truck);
  EXPECT_FALSE(v1.ok());
  EXPECT_EQ(v1.error.rfind(truck, 0), 0u) << v1.error;
  const MeshLoad boxes = load_mesh("/usr/share/assimp/models/glTF/TwoBoxes/TwoBoxes.gltf");
  EXPECT_NE(boxes.error.find("glTF 1.0 is not supported (glTF 2.0 only)"), std::string::npos)
      << boxes.error;
}

}  // namespace
}  // namespace dgtex
