// Implicit surfaces, each quantity against an independent computation:
//  - analytic gradient/Hessian against central differences of f and against AutoDiff;
//  - §1.9's dn against finite differences of ∇f/|∇f|;
//  - the implicit neighbourhood against the parametric neighbourhood of the same surface
//    (torus, ellipsoid): two different formulas (§1.9 vs §1.7) for the same geometry;
//  - the ellipsoid's closed-form K and H.
#include "dgtex/geometry/implicit_surfaces.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;

template <class S>
class ImplicitTest : public ::testing::Test {};
TYPED_TEST_SUITE(ImplicitTest, test::Scalars);

/// The parametric ellipsoid with semi-axes (a, b, c), for cross-checking.
auto parametric_ellipsoid(Vec3<double> axes) {
  return make_surface([axes](auto u, auto v) {
    using T = decltype(u);
    using std::cos, std::sin;
    const T phi = T(2 * kPi) * u, theta = T(kPi) * (v - T(0.5));
    return Vec3<T>(axes(0) * cos(theta) * cos(phi), axes(1) * cos(theta) * sin(phi),
                   axes(2) * sin(theta));
  });
}

template <class Implicit>
void expect_derivatives_match(const Implicit& f, double radius) {
  auto g = test::rng(51);
  for (int i = 0; i < 1000; ++i) {
    const Vec3<double> x = test::uniform_vector<3>(g, -radius, radius);
    const auto d = f.derivatives(x);
    // Against central differences of the value.
    Vec3<double> grad;
    Mat3<double> hess;
    for (int a = 0; a < 3; ++a) {
      const Vec3<double> e = Vec3<double>::Unit(a);
      grad(a) = test::derivative(
          [&](double t) { return Eigen::Matrix<double, 1, 1>(f.value((x + t * e).eval())); })(0);
      hess.row(a) =
          test::derivative([&](double t) { return f.derivatives((x + t * e).eval()).gradient; });
    }
    ASSERT_LE((d.gradient - grad).norm() / std::max(grad.norm(), 1.0), 1e-9);
    ASSERT_LE((d.hessian - hess).norm() / std::max(hess.norm(), 1.0), 1e-9);
    ASSERT_NEAR(d.value, f.value(x), 1e-12 * std::max(1.0, std::abs(d.value)));
    // Against AutoDiff of the same value function.
    const auto ad = autodiff_implicit_derivatives([&f](const auto& p) { return f.value(p); }, x);
    ASSERT_LE((d.gradient - ad.gradient).norm() / std::max(grad.norm(), 1.0), 1e-13);
    ASSERT_LE((d.hessian - ad.hessian).norm() / std::max(hess.norm(), 1.0), 1e-13);
  }
}

TEST(ImplicitTest, BuiltinDerivativesMatchFiniteDifferencesAndAutodiff) {
  expect_derivatives_match(ImplicitSphere<double>{1.7}, 2);
  expect_derivatives_match(ImplicitEllipsoid<double>{}, 3);
  expect_derivatives_match(ImplicitTorus<double>{}, 4);
}

TEST(ImplicitTest, NormalDifferentialMatchesFiniteDifferences) {
  // §1.9's dn holds for any displacement, tangent or not. Step 1e-4: near the torus's centre
  // circle the normal field turns fast (|dn| ~ 50 here), and the default 1e-3 step's truncation
  // error reached 6e-7 there; at 1e-4 the worst case is ~1e-10.
  const ImplicitTorus<double> torus;
  auto g = test::rng(52);
  for (int i = 0; i < 1000; ++i) {
    Vec3<double> x, dx;  // drawn in order (a constructor's arguments are not sequenced)
    x << test::uniform(g, -4, 4), test::uniform(g, -4, 4), test::uniform(g, -1, 1);
    dx << test::uniform(g, -1, 1), test::uniform(g, -1, 1), test::uniform(g, -1, 1);
    const auto d = torus.derivatives(x);
    if (d.gradient.norm() < 1e-3) continue;
    const Vec3<double> fd = test::derivative(
        [&](double t) { return torus.derivatives((x + t * dx).eval()).gradient.normalized(); },
        1e-4);
    ASSERT_LE((implicit_normal_differential(d, dx) - fd).norm() / std::max(fd.norm(), 1e-6), 1e-7);
  }
}

template <class S, class Implicit, class Parametric>
void expect_same_geometry(const Implicit& implicit, const Parametric& parametric, double v_lo,
                          double v_hi, double tol) {
  auto g = test::rng(53);
  for (int i = 0; i < 1000; ++i) {
    const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, v_lo, v_hi));
    const Neighborhood<S> p = neighborhood(parametric, u, v);
    const Neighborhood<S> f = implicit_neighborhood(implicit, p.position);
    ASSERT_TRUE(f.valid() && p.valid());
    const double scale = std::max(std::abs(double(p.kappa1)), std::abs(double(p.kappa2)));
    // Both built-ins are outward under both rules, so even the signs agree.
    ASSERT_LT(double((f.normal - p.normal).norm()), tol);
    ASSERT_NEAR(f.kappa1, p.kappa1, tol * scale);
    ASSERT_NEAR(f.kappa2, p.kappa2, tol * scale);
    ASSERT_NEAR(f.gaussian_curvature, p.gaussian_curvature, tol * scale * scale);
    ASSERT_NEAR(f.mean_curvature, p.mean_curvature, tol * scale);
    if (std::abs(p.kappa1 - p.kappa2) > 1e-3 * scale) {
      ASSERT_NEAR(std::abs(double(f.direction1.dot(p.direction1))), 1, tol);
    }
    EXPECT_EQ(f.normal_source, NormalSource::gradient);
    EXPECT_EQ(p.normal_source, NormalSource::tangent_cross);
    // §1.9's directional normal curvature equals the parametric k_n in the same direction.
    const Vec2<S> udot(S(0.6), S(-0.8));
    const Vec3<S> dir = udot * p.tangents;
    bool ok = false;
    ASSERT_NEAR(implicit_normal_curvature(implicit.derivatives(p.position), dir, &ok),
                normal_curvature(p, udot), tol * scale);
    EXPECT_TRUE(ok);
  }
}

TYPED_TEST(ImplicitTest, TorusAgreesWithTheParametricTorus) {
  using S = TypeParam;
  expect_same_geometry<S>(ImplicitTorus<S>{}, Torus<S>{}, 0, 1, test::tolerance<S>(1e-10, 1e-3));
}

TYPED_TEST(ImplicitTest, SphereAgreesWithTheParametricSphere) {
  using S = TypeParam;
  expect_same_geometry<S>(ImplicitSphere<S>{S(2)}, Sphere<S>{S(2)}, 0.02, 0.98,
                          test::tolerance<S>(1e-12, 1e-4));
}

TEST(ImplicitTest, EllipsoidAgreesWithTheParametricEllipsoidAndItsClosedForms) {
  const Vec3<double> axes(3, 2, 1);
  const ImplicitEllipsoid<double> implicit{axes};
  expect_same_geometry<double>(implicit, parametric_ellipsoid(axes), 0.02, 0.98, 1e-10);
  const double a2 = 9, b2 = 4, c2 = 1;
  auto g = test::rng(54);
  for (int i = 0; i < 1000; ++i) {
    const Vec2<double> uv = test::uniform_box(g, {0, 1}, {0.02, 0.98});
    const auto p = parametric_ellipsoid(axes).derivatives(uv(0), uv(1));
    const Vec3<double>& x = p.position;
    const double q = x(0) * x(0) / (a2 * a2) + x(1) * x(1) / (b2 * b2) + x(2) * x(2) / (c2 * c2);
    const auto nb = implicit_neighborhood(implicit, x);
    EXPECT_NEAR(nb.gaussian_curvature, 1 / (a2 * b2 * c2 * q * q), 1e-12);
    // H = (|x|² − a² − b² − c²) / (2 a²b²c² q^{3/2}): −1/R for a sphere (outward normal).
    EXPECT_NEAR(nb.mean_curvature,
                (x.squaredNorm() - a2 - b2 - c2) / (2 * a2 * b2 * c2 * std::pow(q, 1.5)), 1e-12);
  }
}

TYPED_TEST(ImplicitTest, MongeFrameIsOrthonormalAndRightHanded) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-14, 1e-6);
  auto g = test::rng(55);
  for (int i = 0; i < 1000; ++i) {
    // Every normal direction, including both z hemispheres and near ±z.
    Vec3<S> x = test::uniform_vector<3>(g, -1, 1).template cast<S>();
    if (i % 10 == 0) x(2) = S(1e-3);
    const auto nb = implicit_neighborhood(ImplicitSphere<S>{x.norm()}, x);
    ASSERT_TRUE(nb.valid());
    const Vec3<S> e1 = nb.tangents.row(0), e2 = nb.tangents.row(1);
    ASSERT_NEAR(double(e1.norm()), 1, tol);
    ASSERT_NEAR(double(e2.norm()), 1, tol);
    ASSERT_NEAR(double(e1.dot(e2)), 0, tol);
    ASSERT_LT(double((e1.cross(e2) - nb.normal).norm()), tol);
    EXPECT_EQ(nb.metric, Mat2<S>::Identity());
  }
}

TEST(ImplicitTest, UserImplicitSurfaceUsesAutodiff) {
  // A Goursat-like quartic x⁴ + y⁴ + z⁴ − 1: its AutoDiff derivatives against the closed form.
  const auto quartic = make_implicit([](const auto& p) {
    using T = std::decay_t<decltype(p(0))>;
    return T(p(0) * p(0) * p(0) * p(0) + p(1) * p(1) * p(1) * p(1) + p(2) * p(2) * p(2) * p(2) -
             T(1));
  });
  const Vec3<double> x(0.5, -0.7, 0.3);
  const auto d = quartic.derivatives(x);
  EXPECT_NEAR(d.value, x.array().pow(4).sum() - 1, 1e-15);
  EXPECT_LT((d.gradient - (4 * x.array().pow(3)).matrix()).norm(), 1e-14);
  EXPECT_LT((d.hessian - Mat3<double>((12 * x.array().square()).matrix().asDiagonal())).norm(),
            1e-13);
}

TEST(ImplicitTest, OrientationDiffersFromAnInwardParametrization) {
  // formulas.md §1.2: the two rules may disagree. A sphere parametrized with (v, u) swapped
  // has the inward normal; the implicit one is outward. K agrees, H has opposite signs.
  const Sphere<double> sphere{2};
  const auto inward = make_surface([sphere](auto u, auto v) { return sphere.position(v, u); });
  const auto p = neighborhood(inward, 0.4, 0.3);
  const auto f = implicit_neighborhood(ImplicitSphere<double>{2}, p.position);
  EXPECT_LT((p.normal + f.normal).norm(), 1e-14);
  EXPECT_NEAR(p.gaussian_curvature, f.gaussian_curvature, 1e-14);
  EXPECT_NEAR(p.mean_curvature, -f.mean_curvature, 1e-14);
  EXPECT_NEAR(f.kappa1, -0.5, 1e-14);  // outward: κ = −1/R
}

}  // namespace
}  // namespace dgtex
