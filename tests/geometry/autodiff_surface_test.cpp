// User surfaces by nested AutoDiff: derivatives against (a) central finite differences of the
// position (≥ 10³ seeded cases, float and double; tolerances as in
// parametric_surfaces_test.cpp) and (b) the analytic derivatives of every built-in, through
// its "autodiff twin" (double 1e-12 relative: both exact up to rounding).
#include "dgtex/geometry/autodiff_surface.hpp"

#include <gtest/gtest.h>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "geometry/all_surfaces.hpp"
#include "geometry/surface_checks.hpp"

namespace dgtex {
namespace {

/// The graph surface z = h(x, y) = 0.3 sin(3x) cos(2y) + 0.2 x y over the sheared (u, v)
/// x = u + 0.3 v, y = v (shared with the other geometry tests).
auto wavy() {
  return test::wavy_graph();
}

/// Enneper's minimal surface (H = 0 everywhere), scaled to the unit square.
auto enneper() {
  return make_surface([](auto u, auto v) {
    using T = decltype(u);
    const T a = T(2) * u - T(1), b = T(2) * v - T(1);
    return Vec3<T>(a - a * a * a / T(3) + a * b * b, b - b * b * b / T(3) + b * a * a,
                   a * a - b * b);
  });
}

template <class S>
class AutodiffSurfaces : public ::testing::Test {
 protected:
  const double tol = test::tolerance<S>(2e-7, 1e-5);
};
TYPED_TEST_SUITE(AutodiffSurfaces, test::Scalars);

TYPED_TEST(AutodiffSurfaces, WavyGraphMatchesFiniteDifferences) {
  test::expect_derivatives_match_fd<TypeParam>(wavy(), wavy(), this->tol);
}

TYPED_TEST(AutodiffSurfaces, EnneperMatchesFiniteDifferences) {
  test::expect_derivatives_match_fd<TypeParam>(enneper(), enneper(), this->tol);
}

template <class S, class Builtin>
void expect_twin_matches(const Builtin& surface, double tol, double v_lo = 0, double v_hi = 1) {
  const auto twin = make_surface([surface](auto u, auto v) { return surface.position(u, v); });
  auto g = test::rng(3);
  for (int i = 0; i < 1000; ++i) {
    const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, v_lo, v_hi));
    const SurfaceDerivatives<S> a = surface.derivatives(u, v);
    const SurfaceDerivatives<S> b = twin.derivatives(u, v);
    SurfaceDerivatives<double> ad;
    ad.position = b.position.template cast<double>();
    ad.dpdu = b.dpdu.template cast<double>(), ad.dpdv = b.dpdv.template cast<double>();
    ad.d2pdu2 = b.d2pdu2.template cast<double>(), ad.d2pdv2 = b.d2pdv2.template cast<double>();
    ad.d2pdudv = b.d2pdudv.template cast<double>();
    ASSERT_LE(test::max_relative_deviation(a, ad), tol) << "u=" << u << " v=" << v;
  }
}

TYPED_TEST(AutodiffSurfaces, TwinsOfEveryBuiltinMatchTheAnalyticDerivatives) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-12, 2e-6);
  expect_twin_matches<S>(Plane<S>{}, tol);
  expect_twin_matches<S>(Sphere<S>{S(2)}, tol, 0.01, 0.99);
  expect_twin_matches<S>(Cylinder<S>{}, tol);
  expect_twin_matches<S>(Cone<S>{}, tol, 0, 0.98);
  expect_twin_matches<S>(Torus<S>{}, tol);
  expect_twin_matches<S>(BilinearPatch<S>{}, tol);
  expect_twin_matches<S>(BezierPatch<S>::example(), tol);
}

TEST(AutodiffSurfaces, GaussianCurvatureOfAGraphMatchesItsClosedForm) {
  // K = (h_xx h_yy − h_xy²) / (1 + h_x² + h_y²)², independent of the sheared (u,v).
  const auto s = wavy();
  auto g = test::rng(5);
  for (int i = 0; i < 1000; ++i) {
    const double u = test::uniform(g, 0, 1), v = test::uniform(g, 0, 1);
    const double x = u + 0.3 * v, y = v;
    const double hx = 0.9 * std::cos(3 * x) * std::cos(2 * y) + 0.2 * y;
    const double hy = -0.6 * std::sin(3 * x) * std::sin(2 * y) + 0.2 * x;
    const double hxx = -2.7 * std::sin(3 * x) * std::cos(2 * y);
    const double hyy = -1.2 * std::sin(3 * x) * std::cos(2 * y);
    const double hxy = -1.8 * std::cos(3 * x) * std::sin(2 * y) + 0.2;
    const double w = 1 + hx * hx + hy * hy;
    const auto nb = neighborhood(s, u, v);
    ASSERT_TRUE(nb.valid());
    EXPECT_NEAR(nb.gaussian_curvature, (hxx * hyy - hxy * hxy) / (w * w), 1e-12);
    // Graph formula for H with the upward normal (x_u × x_v has +z here).
    const double h =
        ((1 + hy * hy) * hxx - 2 * hx * hy * hxy + (1 + hx * hx) * hyy) / (2 * std::pow(w, 1.5));
    EXPECT_NEAR(nb.mean_curvature, h, 1e-12);
  }
}

TEST(AutodiffSurfaces, EnneperIsMinimal) {
  const auto s = enneper();
  auto g = test::rng(6);
  for (int i = 0; i < 1000; ++i) {
    const Vec2<double> uv = test::uniform_vector<2>(g, 0, 1);
    const auto nb = neighborhood(s, uv(0), uv(1));
    ASSERT_TRUE(nb.valid());
    EXPECT_NEAR(nb.mean_curvature, 0, 1e-12 * std::abs(nb.kappa1));
    EXPECT_LT(nb.gaussian_curvature, 0);
  }
}

TEST(AutodiffSurfaces, ConstantCoordinatesHaveZeroDerivatives) {
  // A coordinate that does not depend on (u,v) carries no derivative vector at all.
  const auto flat = make_surface([](auto u, auto v) {
    using T = decltype(u);
    return Vec3<T>(u, v, T(2.0));
  });
  const auto d = flat.derivatives(0.25, 0.5);
  EXPECT_EQ(d.position, Vec3<double>(0.25, 0.5, 2));
  EXPECT_EQ(d.dpdu, Vec3<double>(1, 0, 0));
  EXPECT_EQ(d.dpdv, Vec3<double>(0, 1, 0));
  EXPECT_EQ(d.d2pdu2, Vec3<double>::Zero());
  EXPECT_EQ(d.d2pdudv, Vec3<double>::Zero());
  EXPECT_EQ(d.d2pdv2, Vec3<double>::Zero());
}

}  // namespace
}  // namespace dgtex
