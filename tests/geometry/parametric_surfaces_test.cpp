// Built-in parametric surfaces: analytic first and second derivatives against Richardson
// central differences of the position (≥ 10³ seeded cases per surface, float and double).
// Tolerances: double 2e-7 (FD truncation at h = 1e-3 after one Richardson step, and
// rounding ε/h² ≈ 1e-10 for the second differences); float 1e-5 (float rounding of the
// analytic formulas, compared with the double FD reference).
#include "dgtex/geometry/parametric_surfaces.hpp"

#include <gtest/gtest.h>

#include "geometry/surface_checks.hpp"

namespace dgtex {
namespace {

using test::expect_derivatives_match_fd;

template <class S>
class ParametricSurfaces : public ::testing::Test {
 protected:
  const double tol = test::tolerance<S>(2e-7, 1e-5);
};
TYPED_TEST_SUITE(ParametricSurfaces, test::Scalars);

TYPED_TEST(ParametricSurfaces, PlaneMatchesFiniteDifferences) {
  using S = TypeParam;
  Plane<S> p{Vec3<S>(1, -2, 0.5), Vec3<S>(0.3, 1, -2), Vec3<S>(-1, 0.2, 0.7)};
  Plane<double> q{Vec3<double>(1, -2, 0.5), Vec3<double>(0.3, 1, -2), Vec3<double>(-1, 0.2, 0.7)};
  expect_derivatives_match_fd<S>(p, q, this->tol);
}

TYPED_TEST(ParametricSurfaces, SphereMatchesFiniteDifferences) {
  using S = TypeParam;
  expect_derivatives_match_fd<S>(Sphere<S>{S(2.5)}, Sphere<double>{2.5}, this->tol, 0.01, 0.99);
}

TYPED_TEST(ParametricSurfaces, CylinderMatchesFiniteDifferences) {
  using S = TypeParam;
  expect_derivatives_match_fd<S>(Cylinder<S>{S(0.7), S(3)}, Cylinder<double>{0.7, 3}, this->tol);
}

TYPED_TEST(ParametricSurfaces, ConeMatchesFiniteDifferences) {
  using S = TypeParam;
  expect_derivatives_match_fd<S>(Cone<S>{S(1.5), S(2)}, Cone<double>{1.5, 2}, this->tol, 0.0, 0.98);
}

TYPED_TEST(ParametricSurfaces, TorusMatchesFiniteDifferences) {
  using S = TypeParam;
  expect_derivatives_match_fd<S>(Torus<S>{S(3), S(1)}, Torus<double>{3, 1}, this->tol);
}

TYPED_TEST(ParametricSurfaces, BilinearPatchMatchesFiniteDifferences) {
  using S = TypeParam;
  BilinearPatch<S> p{Vec3<S>(0, 0, 0), Vec3<S>(2, 0.3, 0.1), Vec3<S>(-0.2, 1.5, 0.4),
                     Vec3<S>(1.7, 1.9, -0.8)};
  BilinearPatch<double> q{p.p00.template cast<double>(), p.p10.template cast<double>(),
                          p.p01.template cast<double>(), p.p11.template cast<double>()};
  expect_derivatives_match_fd<S>(p, q, this->tol);
}

TYPED_TEST(ParametricSurfaces, BezierPatchMatchesFiniteDifferences) {
  using S = TypeParam;
  expect_derivatives_match_fd<S>(BezierPatch<S>::example(), BezierPatch<double>::example(),
                                 this->tol);
}

/// uv_of(position(u, v)) = (u, v) at 1000 seeded points with v in [v_lo, v_hi].
template <class S, class Surface>
void expect_uv_of_inverts_position(const Surface& surface, double v_lo, double v_hi, double tol) {
  auto g = test::rng(31);
  for (int k = 0; k < 1000; ++k) {
    const S u = S(test::uniform(g, 0, 0.999)), v = S(test::uniform(g, v_lo, v_hi));
    const Vec2<S> back = surface.uv_of(surface.derivatives(u, v).position);
    ASSERT_NEAR(double(back(0)), double(u), tol) << "u=" << u << " v=" << v;
    ASSERT_NEAR(double(back(1)), double(v), tol) << "u=" << u << " v=" << v;
  }
}

TYPED_TEST(ParametricSurfaces, UvOfInvertsPosition) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-12, 2e-5);
  expect_uv_of_inverts_position<S>(
      Plane<S>{Vec3<S>(1, -2, 0.5), Vec3<S>(2, 0.3, 0), Vec3<S>(-0.4, 1.5, 0.5)}, 0, 1, tol);
  expect_uv_of_inverts_position<S>(Sphere<S>{S(2)}, 0.01, 0.99, tol);
  expect_uv_of_inverts_position<S>(Cylinder<S>{S(1.5), S(3)}, 0, 1, tol);
  expect_uv_of_inverts_position<S>(Cone<S>{S(1), S(2)}, 0, 0.99, tol);
  expect_uv_of_inverts_position<S>(Torus<S>{S(3), S(1)}, 0, 0.999, tol);
}

TEST(ParametricSurfaces, UvOfWrapsAngleIntoTheUnitInterval) {
  // Just below the seam, u → 1⁻; on it, 0 (not 1, and never negative).
  const Sphere<double> s{1};
  EXPECT_EQ(s.uv_of(Vec3<double>(1, 0, 0))(0), 0);
  const double u = s.uv_of(Vec3<double>(1, -1e-9, 0))(0);
  EXPECT_GT(u, 0.999999);
  EXPECT_LT(u, 1);
  EXPECT_EQ(s.uv_of(Vec3<double>(1, -1e-300, 0))(0), 0);  // u + 1 rounds to 1: the seam
  EXPECT_EQ(Sphere<float>{1}.uv_of(Vec3<float>(1, -1e-30f, 0))(0), 0.0f);
  // Off the sphere radially: the same (u, v); past a pole: v clamps to [0, 1].
  EXPECT_LT((s.uv_of(Vec3<double>(0, 3, 0)) - Vec2<double>(0.25, 0.5)).norm(), 1e-15);
  EXPECT_EQ(s.uv_of(Vec3<double>(0, 0, 1.5))(1), 1);
  const Torus<double> t{3, 1};
  EXPECT_LT((t.uv_of(Vec3<double>(-2, 0, 0)) - Vec2<double>(0.5, 0.5)).norm(), 1e-15);
}

TEST(ParametricSurfaces, BezierPatchInterpolatesItsCornerControlPoints) {
  const auto b = BezierPatch<double>::example();
  EXPECT_LT((b.derivatives(0, 0).position - b.control[0][0]).norm(), 1e-15);
  EXPECT_LT((b.derivatives(1, 0).position - b.control[3][0]).norm(), 1e-15);
  EXPECT_LT((b.derivatives(0, 1).position - b.control[0][3]).norm(), 1e-15);
  EXPECT_LT((b.derivatives(1, 1).position - b.control[3][3]).norm(), 1e-15);
  // The end tangent of a cubic is 3·(P1 − P0).
  EXPECT_LT((b.derivatives(0, 0).dpdu - 3 * (b.control[1][0] - b.control[0][0])).norm(), 1e-14);
}

TEST(ParametricSurfaces, BilinearPatchInterpolatesItsCorners) {
  const BilinearPatch<double> p;
  EXPECT_EQ(p.derivatives(0, 0).position, p.p00);
  EXPECT_EQ(p.derivatives(1, 0).position, p.p10);
  EXPECT_EQ(p.derivatives(0, 1).position, p.p01);
  EXPECT_EQ(p.derivatives(1, 1).position, p.p11);
}

}  // namespace
}  // namespace dgtex
