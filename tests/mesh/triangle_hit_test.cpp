// A mesh triangle as the data path sees it (mesh/triangle_hit.hpp), against independent values:
// a triangle cut from a sphere with its exact (radial) vertex normals has the sphere's
// curvature to the discretisation's order (H = −1/R, K = 1/R², outward); flat normals give
// K = H = 0; the tangents are the §2 solve's; position, UVs and the shading normal are the
// barycentric blends; mirrored UVs keep the surface normal on the shading side; a triangle
// without UVs is parametrised by its barycentrics.
#include "dgtex/mesh/triangle_hit.hpp"

#include <gtest/gtest.h>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/tangents.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

using P3 = std::array<Vec3<double>, 3>;
using U3 = std::array<Vec2<double>, 3>;

TEST(TriangleHit, SmallSphereTrianglesHaveTheSpheresCurvature) {
  // Triangles of angular size h on a sphere of radius R: the interpolated radial normals' D is
  // the sphere's to O(h²).
  const double R = 2;
  const Sphere<double> sphere{R};
  auto g = test::rng(701);
  for (int k = 0; k < 1000; ++k) {
    const double u = test::uniform(g, 0, 1), v = test::uniform(g, 0.2, 0.8), h = 1e-3;
    const U3 uv = {Vec2<double>(u, v), Vec2<double>(u + h, v), Vec2<double>(u, v + h)};
    P3 p, n;
    for (int c = 0; c < 3; ++c) {
      p[c] = sphere.derivatives(uv[c](0), uv[c](1)).position;
      n[c] = p[c] / R;
    }
    const TriangleFrame f = triangle_frame(p, n, &uv);
    ASSERT_TRUE(f.uv_parameters);
    const FaceTangents t = face_tangents(p.data(), uv.data());
    EXPECT_EQ(f.tangents, t.dpduv);
    const double b1 = test::uniform(g, 0, 0.5), b2 = test::uniform(g, 0, 0.5);
    const TriangleHit hit = triangle_hit(f, p, n, &uv, b1, b2);
    ASSERT_TRUE(hit.surface.valid()) << to_string(hit.surface.status);
    EXPECT_NEAR(hit.surface.mean_curvature, -1 / R, 1e-3);
    EXPECT_NEAR(hit.surface.gaussian_curvature, 1 / (R * R), 1e-3);
    const Vec3<double> x = (1 - b1 - b2) * p[0] + b1 * p[1] + b2 * p[2];
    EXPECT_LT((hit.surface.position - x).norm(), 1e-14);
    EXPECT_LT((hit.uv - ((1 - b1 - b2) * uv[0] + b1 * uv[1] + b2 * uv[2])).norm(), 1e-15);
    EXPECT_LT((hit.shading_normal - x.normalized()).norm(), 1e-6);
    EXPECT_GT(hit.surface.normal.dot(hit.shading_normal), 0.999);
  }
}

TEST(TriangleHit, FlatNormalsAreFlatAndMirroredUvsKeepTheSide) {
  const P3 p = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0)};
  const Vec3<double> up(0, 0, 1);
  const P3 n = {up, up, up};
  const U3 uv = {Vec2<double>(0, 0), Vec2<double>(1, 0), Vec2<double>(0, 1)};
  const U3 mirrored = {Vec2<double>(1, 0), Vec2<double>(0, 0), Vec2<double>(1, 1)};  // u → 1 − u
  for (const U3* w : {&uv, &mirrored}) {
    const TriangleFrame f = triangle_frame(p, n, w);
    const TriangleHit hit = triangle_hit(f, p, n, w, 0.25, 0.25);
    ASSERT_TRUE(hit.surface.valid());
    EXPECT_EQ(hit.surface.gaussian_curvature, 0);
    EXPECT_EQ(hit.surface.mean_curvature, 0);
    EXPECT_LT((hit.surface.normal - up).norm(), 1e-15);  // x_u × x_v flips with the UVs
    EXPECT_LT((hit.shading_normal - up).norm(), 1e-15);
  }
}

TEST(TriangleHit, WithoutUvsTheBarycentricsParametriseIt) {
  const P3 p = {Vec3<double>(0, 0, 0), Vec3<double>(2, 0, 0), Vec3<double>(0, 1, 0.5)};
  const P3 n = {Vec3<double>(0, 0, 1), Vec3<double>(0.1, 0, 1).normalized(),
                Vec3<double>(0, -0.2, 1).normalized()};
  const U3 collapsed = {Vec2<double>(0.3, 0.3), Vec2<double>(0.3, 0.3), Vec2<double>(0.3, 0.3)};
  for (const U3* w : {static_cast<const U3*>(nullptr), &collapsed}) {
    const TriangleFrame f = triangle_frame(p, n, w);
    EXPECT_FALSE(f.uv_parameters);
    EXPECT_LT((f.tangents.row(0) - (p[1] - p[0])).norm(), 1e-15);
    EXPECT_LT((f.tangents.row(1) - (p[2] - p[0])).norm(), 1e-15);
    const TriangleHit hit = triangle_hit(f, p, n, w, 0.2, 0.3);
    ASSERT_TRUE(hit.surface.valid());
    EXPECT_EQ(hit.surface.uv, Vec2<double>(0.2, 0.3));
    EXPECT_EQ(hit.uv, w ? Vec2<double>(0.3, 0.3) : Vec2<double>::Zero());
    EXPECT_TRUE(std::isfinite(hit.surface.mean_curvature));
  }
}

}  // namespace
}  // namespace dgtex
