// Bad input never crashes or lies: poles, apexes, collapsed patches, zero gradients, NaN/Inf
// and overflow each give an invalid Neighborhood with the right reason, and no field of it
// is NaN.
#include <gtest/gtest.h>

#include <limits>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/implicit_surfaces.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "geometry/all_surfaces.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

template <class S>
class BadInput : public ::testing::Test {};
TYPED_TEST_SUITE(BadInput, test::Scalars);

/// Invalid with `why`, and every field finite (zero apart from position/uv).
template <class S>
void expect_invalid(const Neighborhood<S>& nb, Status why) {
  EXPECT_FALSE(nb.valid());
  EXPECT_EQ(nb.status, why) << "got: " << to_string(nb.status);
  EXPECT_TRUE(nb.position.allFinite() && nb.uv.allFinite() && nb.normal.allFinite());
  EXPECT_EQ(nb.normal, Vec3<S>::Zero());
  EXPECT_EQ(nb.curvature, Mat2<S>::Zero());
  EXPECT_EQ(nb.gaussian_curvature, S(0));
  EXPECT_EQ(nb.kappa1, S(0));
}

TYPED_TEST(BadInput, SpherePolesAreDegenerate) {
  using S = TypeParam;
  expect_invalid(neighborhood(Sphere<S>{}, S(0.3), S(0)), Status::degenerate_tangents);
  expect_invalid(neighborhood(Sphere<S>{}, S(0.3), S(1)), Status::degenerate_tangents);
  // Just off the pole the neighbourhood is valid and still a sphere's.
  const auto near = neighborhood(Sphere<S>{}, S(0.3), S(1e-3));
  ASSERT_TRUE(near.valid());
  EXPECT_NEAR(near.gaussian_curvature, 1, test::tolerance<S>(1e-9, 1e-2));
}

TYPED_TEST(BadInput, ConeApexIsDegenerate) {
  using S = TypeParam;
  expect_invalid(neighborhood(Cone<S>{}, S(0.7), S(1)), Status::degenerate_tangents);
}

TYPED_TEST(BadInput, CollapsedPatchesAreDegenerate) {
  using S = TypeParam;
  // Two corners coincide: the edge v = 0 collapses to a point (x_u = 0 there).
  BilinearPatch<S> wedge{Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), Vec3<S>(0, 1, 0), Vec3<S>(1, 1, 0.5)};
  expect_invalid(neighborhood(wedge, S(0.5), S(0)), Status::degenerate_tangents);
  // All four corners collinear: x_u ∥ x_v everywhere.
  BilinearPatch<S> line{Vec3<S>(0, 0, 0), Vec3<S>(1, 1, 1), Vec3<S>(2, 2, 2), Vec3<S>(3, 3, 3)};
  expect_invalid(neighborhood(line, S(0.4), S(0.6)), Status::degenerate_tangents);
  // A Bézier patch whose control points all coincide.
  BezierPatch<S> point;
  for (auto& row : point.control)
    for (auto& c : row)
      c = Vec3<S>(1, 2, 3);
  expect_invalid(neighborhood(point, S(0.5), S(0.5)), Status::degenerate_tangents);
}

TYPED_TEST(BadInput, NonFiniteParametersAreReportedForEverySurface) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  test::for_each_surface<S>([&](const char* name, const auto& surf, const auto&, double, double) {
    SCOPED_TRACE(name);
    expect_invalid(neighborhood(surf, nan, S(0.5)), Status::non_finite_input);
    expect_invalid(neighborhood(surf, S(0.5), inf), Status::non_finite_input);
    expect_invalid(neighborhood(surf, -inf, nan), Status::non_finite_input);
  });
}

TYPED_TEST(BadInput, NonFiniteSurfaceParametersAreReported) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  expect_invalid(neighborhood(Sphere<S>{nan}, S(0.3), S(0.4)), Status::non_finite_input);
}

TYPED_TEST(BadInput, OverflowIsANonFiniteResult) {
  using S = TypeParam;
  // Finite derivatives whose products (x_u × x_v, G) overflow.
  const S huge = std::sqrt(std::numeric_limits<S>::max());
  expect_invalid(neighborhood(Sphere<S>{huge}, S(0.3), S(0.4)), Status::non_finite_result);
}

TYPED_TEST(BadInput, ImplicitZeroGradientIsReported) {
  using S = TypeParam;
  // The centre of a sphere (∇f = 0) and the apex of the double cone x² + y² − z² = 0.
  expect_invalid(implicit_neighborhood(ImplicitSphere<S>{}, Vec3<S>(0, 0, 0)),
                 Status::zero_gradient);
  const auto cone = make_implicit([](const auto& p) {
    using T = std::decay_t<decltype(p(0))>;
    return T(p(0) * p(0) + p(1) * p(1) - p(2) * p(2));
  });
  expect_invalid(implicit_neighborhood(cone, Vec3<S>(0, 0, 0)), Status::zero_gradient);
  // Off the apex the cone is fine.
  EXPECT_TRUE(implicit_neighborhood(cone, Vec3<S>(1, 0, 1)).valid());
}

TYPED_TEST(BadInput, ImplicitNonFinitePointsAreReported) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  expect_invalid(implicit_neighborhood(ImplicitTorus<S>{}, Vec3<S>(nan, 0, 1)),
                 Status::non_finite_input);
  expect_invalid(implicit_neighborhood(ImplicitEllipsoid<S>{},
                                       Vec3<S>(std::numeric_limits<S>::infinity(), 0, 0)),
                 Status::non_finite_input);
}

TYPED_TEST(BadInput, ImplicitNormalCurvatureAlongTheNormalIsRefused) {
  using S = TypeParam;
  const auto d = ImplicitSphere<S>{}.derivatives(Vec3<S>(0, 0, 1));
  bool ok = true;
  EXPECT_EQ(implicit_normal_curvature(d, Vec3<S>(0, 0, 1), &ok), S(0));
  EXPECT_FALSE(ok);
  EXPECT_NEAR(implicit_normal_curvature(d, Vec3<S>(1, 0, 1), &ok), -1, 1e-6);
  EXPECT_TRUE(ok);
}

TEST(BadInput, StatusesHaveReadableNames) {
  EXPECT_EQ(to_string(Status::ok), "ok");
  EXPECT_EQ(to_string(Status::degenerate_tangents), "degenerate tangents (x_u x x_v = 0)");
  EXPECT_EQ(to_string(Status::zero_gradient), "zero gradient");
}

}  // namespace
}  // namespace dgtex
