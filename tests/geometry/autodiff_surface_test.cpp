// User surfaces by nested AutoDiff: derivatives against (a) central finite differences of the
// position (≥ 10³ seeded cases, float and double; tolerances as in
// parametric_surfaces_test.cpp) and (b) the analytic derivatives of every built-in, through
// its "autodiff twin" (double 1e-12 relative: both exact up to rounding). The SIMD-evaluated
// surfaces (make_simd_surface) against the one-point AutoDiff they must equal, lane by lane.
#include "dgtex/geometry/autodiff_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "geometry/all_surfaces.hpp"
#include "geometry/surface_checks.hpp"
#include "support/finite_differences.hpp"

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
    const SurfaceDerivatives<double> ad = twin.derivatives(u, v).template cast<double>();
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

/// A surface that uses every elementary function AutoDiff has without a branch but atan2
/// (Eigen's nested atan2 allocates, and GCC 12 flags it; see atan2_sink), constants in every
/// spelling (T(c), plain doubles, ints) and a constant coordinate: what a SIMD surface must
/// accept.
constexpr auto kitchen_sink = [](auto u, auto v) {
  using T = decltype(u);
  using std::cos, std::cosh, std::exp, std::log, std::sin, std::sinh, std::sqrt, std::tan,
      std::tanh, std::asin, std::acos;
  const T r = sqrt(T(1.5) + u * u) + exp(0.3 * v) - log(2 + v);
  const T a = tan(0.5 * v) + tanh(u - v) - 1 / (2 + u);
  const T b = sinh(0.2 * u) * cosh(v / 2) + asin(0.4 * u) - acos(0.3 * v);
  return Vec3<T>(r * cos(a), r * sin(a) + b, T(2));
};

/// atan2, which SIMD surfaces take from dgtex (fixed-size derivatives): checked against finite
/// differences of the plain-double position.
constexpr auto atan2_sink = [](auto u, auto v) {
  using T = decltype(u);
  using std::atan2, std::cos, std::sin;
  const T a = atan2(v - 0.4, u + 1) + atan2(T(0.5) * u * v, 2 - v);
  return Vec3<T>(cos(a) * (1 + u), sin(a) * (1 + u), a * v);
};

template <class S, class F>
void expect_simd_blocks_match_one_point(const F& position, double tol) {
  const auto simd = make_simd_surface(position);
  const auto one = make_surface(position);
  constexpr int n = block_size<S>;
  auto g = test::rng(7);
  for (int i = 0; i < 100; ++i) {  // 100 blocks: 1600 float or 400 double points
    S u[n], v[n];
    for (int k = 0; k < n; ++k)
      u[k] = S(test::uniform(g, 0, 1)), v[k] = S(test::uniform(g, 0, 1));
    DerivativeBlock<S, n> d;
    simd.derivatives(u, v, d);
    for (int k = 0; k < n; ++k) {
      const SurfaceDerivatives<double> rd = one.derivatives(u[k], v[k]).template cast<double>();
      ASSERT_LE(test::max_relative_deviation(d.get(k), rd), tol) << "u=" << u[k] << " v=" << v[k];
    }
  }
}

TYPED_TEST(AutodiffSurfaces, SimdBlocksEqualTheOnePointAutodiff) {
  // The same arithmetic on lanes; only the elementary functions differ (vectorised: a few ulp,
  // amplified by the second derivatives' sums), and in float the precision of the arithmetic
  // (the one-point call evaluates in double).
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-14, 2e-6);
  expect_simd_blocks_match_one_point<S>(test::wavy_position, tol);
  expect_simd_blocks_match_one_point<S>(kitchen_sink, tol);
  const Torus<S> torus;
  expect_simd_blocks_match_one_point<S>([torus](auto u, auto v) { return torus.position(u, v); },
                                        tol);
  // No functions: in double bit for bit; in float the one-point call evaluates in double and
  // rounds, the lanes in float, so they agree to float rounding.
  const BezierPatch<S> patch = BezierPatch<S>::example();
  expect_simd_blocks_match_one_point<S>([patch](auto u, auto v) { return patch.position(u, v); },
                                        test::tolerance<S>(0.0, 5e-6));
}

TYPED_TEST(AutodiffSurfaces, KitchenSinkMatchesFiniteDifferences) {
  test::expect_derivatives_match_fd<TypeParam>(make_surface(kitchen_sink),
                                               make_surface(kitchen_sink), this->tol);
}

/// One point of a SIMD surface's block evaluation: (u, v) in a block of points around it.
template <class Surface>
struct OneLaneOf {
  Surface surface;
  template <class S>
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    constexpr int n = block_size<S>;
    S us[n], vs[n];
    for (int k = 0; k < n; ++k)
      us[k] = u * S(1 + 0.01 * k), vs[k] = v * S(1 - 0.01 * k);
    const int lane = 3 % n;
    us[lane] = u, vs[lane] = v;
    DerivativeBlock<S, n> d;
    surface.derivatives(us, vs, d);
    return d.get(lane);
  }
};

TYPED_TEST(AutodiffSurfaces, SimdAtan2MatchesFiniteDifferences) {
  // The reference's position is the callable on plain doubles: no AutoDiff in it.
  const auto simd = make_simd_surface(atan2_sink);
  test::expect_derivatives_match_fd<TypeParam>(OneLaneOf<decltype(simd)>{simd},
                                               make_surface(atan2_sink), this->tol);
}

TYPED_TEST(AutodiffSurfaces, ANonFiniteLaneStaysInItsLane) {
  using S = TypeParam;
  constexpr int n = block_size<S>;
  const auto simd = make_simd_surface(kitchen_sink);
  S u[n], v[n];
  for (int k = 0; k < n; ++k)
    u[k] = S(0.1) + S(0.8) * S(k) / n, v[k] = S(0.35);
  u[1] = std::numeric_limits<S>::quiet_NaN();
  v[2] = std::numeric_limits<S>::infinity();
  DerivativeBlock<S, n> d;
  simd.derivatives(u, v, d);
  for (int k = 0; k < n; ++k) {
    const SurfaceDerivatives<S> got = d.get(k);
    if (k == 1 || k == 2) {
      EXPECT_FALSE(std::isfinite(got.position(0))) << k;
      continue;
    }
    const SurfaceDerivatives<double> ref =
        make_surface(kitchen_sink).derivatives(double(u[k]), double(v[k]));
    EXPECT_LE(test::max_relative_deviation(got, ref), test::tolerance<S>(1e-14, 2e-6)) << k;
  }
  // And the neighbourhoods say why those two are invalid, as the one-point call does.
  std::vector<Vec2<S>> uv;
  for (int k = 0; k < n; ++k)
    uv.emplace_back(u[k], v[k]);
  std::vector<Neighborhood<S>> out(n);
  neighborhoods(simd, std::span<const Vec2<S>>(uv), std::span(out));
  for (int k = 0; k < n; ++k)
    EXPECT_EQ(out[k].status, k == 1 || k == 2 ? Status::non_finite_input : Status::ok) << k;
}

}  // namespace
}  // namespace dgtex
