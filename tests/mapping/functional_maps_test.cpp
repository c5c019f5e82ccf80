// Functional parametrizations (§11): Jacobians against central differences of the maps
// (≥ 10³ seeded points each, float and double), induced tangents against finite differences
// of the explicit inverse map onto an ellipsoid (formulas.md [11-T-*]), and the seam, pole
// and singular cases.
#include "dgtex/mapping/functional_maps.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <numbers>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;

template <class S>
class FunctionalMaps : public ::testing::Test {};
TYPED_TEST_SUITE(FunctionalMaps, test::Scalars);

using MapFn = MapSample<double> (*)(const Vec3<double>&);

template <class S>
void expect_jacobian_matches_fd(MapSample<S> (*map)(const Vec3<S>&), MapFn ref, double tol,
                                unsigned seed) {
  auto g = test::rng(seed);
  int tested = 0;
  while (tested < 1000) {
    const Vec3<double> x = test::uniform_vector<3>(g, -2, 2);
    // Away from the atan2 seam (the −x half-plane), where FD would straddle the jump.
    if (x(0) < 0 && std::abs(x(1)) < 0.05) continue;
    const MapSample<S> m = map(x.cast<S>());
    ASSERT_TRUE(m.valid());
    const Vec3<double> xs = x.cast<S>().template cast<double>();
    Mat32<double> fd;
    for (int a = 0; a < 3; ++a)
      fd.row(a) = test::derivative(
          [&](double t) { return ref((xs + t * Vec3<double>::Unit(a)).eval()).uv; }, 1e-4);
    const double scale = std::max(fd.norm(), 1e-6);
    ASSERT_LE((m.duv_dxyz.template cast<double>() - fd).norm() / scale, tol) << x;
    ASSERT_LE((m.uv.template cast<double>() - ref(xs).uv).norm(), test::tolerance<S>(0, 1e-6));
    ++tested;
  }
}

TYPED_TEST(FunctionalMaps, JacobiansMatchFiniteDifferences) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-8, 1e-5);
  expect_jacobian_matches_fd<S>(planar_map<S>, planar_map<double>, tol, 81);
  expect_jacobian_matches_fd<S>(cylindrical_map<S>, cylindrical_map<double>, tol, 82);
  expect_jacobian_matches_fd<S>(spherical_map<S>, spherical_map<double>, tol, 83);
}

TYPED_TEST(FunctionalMaps, CubeJacobianMatchesFiniteDifferencesOnEveryFace) {
  using S = TypeParam;
  auto g = test::rng(84);
  int per_face[6] = {};
  for (int i = 0; i < 6000; ++i) {
    const Vec3<double> x = test::uniform_vector<3>(g, -2, 2);
    const auto m = cube_map(Vec3<S>(x.cast<S>()));
    const auto a = cube_map(x);
    ASSERT_TRUE(m.valid());
    // FD only where the neighbourhood stays on one face.
    const Vec3<double> ax = x.cwiseAbs();
    std::sort(const_cast<double*>(ax.data()), const_cast<double*>(ax.data()) + 3);
    if (ax(2) - ax(1) < 1e-2) continue;
    Mat32<double> fd;
    for (int k = 0; k < 3; ++k)
      fd.row(k) = test::derivative(
          [&](double t) { return cube_map((x + t * Vec3<double>::Unit(k)).eval()).uv; }, 1e-4);
    ASSERT_LE((m.duv_dxyz.template cast<double>() - fd).norm() / fd.norm(),
              test::tolerance<S>(1e-8, 1e-5));
    ASSERT_EQ(m.face, a.face);
    ASSERT_GE(a.uv.minCoeff(), 0.0);
    ASSERT_LE(a.uv.maxCoeff(), 1.0);
    ++per_face[int(a.face)];
  }
  for (int f = 0; f < 6; ++f)
    EXPECT_GT(per_face[f], 100) << "face " << f;
}

TEST(FunctionalMaps, CubeFollowsOpenGLsTable) {
  // +x face: sc = −z, tc = −y, ma = x.
  const auto m = cube_map(Vec3<double>(1, 0.5, -0.25));
  EXPECT_EQ(m.face, CubeFace::pos_x);
  EXPECT_DOUBLE_EQ(m.uv(0), 0.625);
  EXPECT_DOUBLE_EQ(m.uv(1), 0.25);
  EXPECT_EQ(cube_map(Vec3<double>(-3, 1, 2)).face, CubeFace::neg_x);
  EXPECT_EQ(cube_map(Vec3<double>(0, 2, 1)).face, CubeFace::pos_y);
  EXPECT_EQ(cube_map(Vec3<double>(0, -2, 1)).face, CubeFace::neg_y);
  EXPECT_EQ(cube_map(Vec3<double>(0.1, 0, 1)).face, CubeFace::pos_z);
  EXPECT_EQ(cube_map(Vec3<double>(0.1, 0, -1)).face, CubeFace::neg_z);
  // −z face: sc = −x, so +x is at the left (u < ½).
  EXPECT_LT(cube_map(Vec3<double>(0.5, 0, -1)).uv(0), 0.5);
}

TEST(FunctionalMaps, SphericalLatitudeUsesTheCorrectedSign) {
  // formulas.md §11.3: +atan2 — the north pole direction has v → 1.
  EXPECT_NEAR(spherical_map(Vec3<double>(1e-3, 0, 1)).uv(1), 1, 1e-3);
  EXPECT_NEAR(spherical_map(Vec3<double>(1e-3, 0, -1)).uv(1), 0, 1e-3);
  EXPECT_DOUBLE_EQ(spherical_map(Vec3<double>(1, 0, 0)).uv(0), 0.5);
  EXPECT_DOUBLE_EQ(spherical_map(Vec3<double>(0, 1, 0)).uv(0), 0.75);
}

TEST(FunctionalMaps, SeamHasAOneSidedContinuousJacobian) {
  // Across the −x half-plane u jumps from ≈1 to ≈0, but the Jacobian has no 2π jump, and it
  // matches the one-sided finite difference on each side.
  for (MapFn map : {MapFn(cylindrical_map<double>), MapFn(spherical_map<double>)}) {
    const double d = 1e-9;
    const auto above = map(Vec3<double>(-1, d, 0.3)), below = map(Vec3<double>(-1, -d, 0.3));
    EXPECT_NEAR(above.uv(0), 1, 1e-8);
    EXPECT_NEAR(below.uv(0), 0, 1e-8);
    EXPECT_LT((above.duv_dxyz - below.duv_dxyz).norm(), 1e-8);
    const double h = 1e-5;  // one-sided along +y from above the seam
    const double fd = (map(Vec3<double>(-1, d + h, 0.3)).uv(0) - above.uv(0)) / h;
    EXPECT_NEAR(above.duv_dxyz(1, 0), fd, 1e-5);
    // Exactly on the seam (y = +0) too.
    const auto on = map(Vec3<double>(-1, 0, 0.3));
    EXPECT_TRUE(on.valid());
    EXPECT_LT((on.duv_dxyz - above.duv_dxyz).norm(), 1e-8);
  }
}

TYPED_TEST(FunctionalMaps, PolesAndNonFinitePointsAreInvalid) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  for (auto map : {cylindrical_map<S>, spherical_map<S>}) {
    const auto pole = map(Vec3<S>(0, 0, 1));
    EXPECT_EQ(pole.status, Status::pole);
    EXPECT_EQ(pole.duv_dxyz, Mat32<S>::Zero());
    EXPECT_TRUE(pole.uv.allFinite());
  }
  EXPECT_EQ(cube_map(Vec3<S>(0, 0, 0)).status, Status::pole);
  EXPECT_EQ(spherical_map(Vec3<S>(0, 0, 0)).status, Status::pole);
  for (auto map : {planar_map<S>, cylindrical_map<S>, spherical_map<S>, cube_map<S>}) {
    const auto m = map(Vec3<S>(nan, 0, 1));
    EXPECT_EQ(m.status, Status::non_finite_input);
    EXPECT_TRUE(m.duv_dxyz.allFinite() && m.uv.allFinite());
  }
  // Near, not on, the axis the sample is valid and finite.
  EXPECT_TRUE(spherical_map(Vec3<S>(S(1e-3), 0, 1)).valid());
}

// ---------------------------------------------------- §11.1 induced tangents

const Vec3<double> kAxes(1.5, 1.2, 0.8);

/// The point of the ellipsoid hit from the origin along `dir`.
Vec3<double> on_ellipsoid(const Vec3<double>& dir) {
  return dir / std::sqrt(dir.cwiseQuotient(kAxes).squaredNorm());
}

Vec3<double> ellipsoid_normal(const Vec3<double>& x) {
  return x.cwiseQuotient(kAxes.cwiseProduct(kAxes));
}

/// Explicit inverses (u,v) → ellipsoid point of each map.
Vec3<double> spherical_inverse(double u, double v) {
  const double lon = 2 * kPi * (u - 0.5), lat = kPi * (v - 0.5);
  return on_ellipsoid(
      Vec3<double>(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
}
Vec3<double> cylindrical_inverse(double u, double v) {
  const double lon = 2 * kPi * (u - 0.5), z = 2 * v - 1;
  const double c = std::cos(lon), s = std::sin(lon);
  const double rho = std::sqrt((1 - z * z / (kAxes(2) * kAxes(2))) /
                               (c * c / (kAxes(0) * kAxes(0)) + s * s / (kAxes(1) * kAxes(1))));
  return Vec3<double>(rho * c, rho * s, z);
}
Vec3<double> planar_inverse(double u, double v) {
  const double x = 2 * u - 1, y = 2 * v - 1;
  return Vec3<double>(
      x, y,
      kAxes(2) * std::sqrt(1 - x * x / (kAxes(0) * kAxes(0)) - y * y / (kAxes(1) * kAxes(1))));
}
Vec3<double> cube_pos_z_inverse(double u, double v) {  // +z: sc = x, tc = −y
  return on_ellipsoid(Vec3<double>(2 * u - 1, -(2 * v - 1), 1));
}

void expect_tangents_match_inverse(MapFn map, Vec3<double> (*inverse)(double, double), double u_lo,
                                   double u_hi, double v_lo, double v_hi) {
  auto g = test::rng(85);
  for (int i = 0; i < 1000; ++i) {
    const double u = test::uniform(g, u_lo, u_hi), v = test::uniform(g, v_lo, v_hi);
    const Vec3<double> x = inverse(u, v);
    const MapSample<double> m = map(x);
    ASSERT_TRUE(m.valid());
    ASSERT_LT((m.uv - Vec2<double>(u, v)).norm(), 1e-12);  // the inverse is right
    const auto t = tangents_from_map(m.duv_dxyz, ellipsoid_normal(x));
    ASSERT_TRUE(t.valid());
    Mat23<double> fd;
    fd << test::derivative([&](double h) { return inverse(u + h, v); }, 1e-4),
        test::derivative([&](double h) { return inverse(u, v + h); }, 1e-4);
    ASSERT_LE((t.tangents - fd).norm() / fd.norm(), 1e-8) << "u=" << u << " v=" << v;
    // Scaling N changes nothing (formulas.md §11.1).
    const auto t2 = tangents_from_map(m.duv_dxyz, Vec3<double>(-7.5 * ellipsoid_normal(x)));
    ASSERT_LE((t2.tangents - t.tangents).norm() / t.tangents.norm(), 1e-13);
  }
}

TEST(FunctionalMaps, TangentsMatchTheExplicitInverseOnAnEllipsoid) {
  expect_tangents_match_inverse(spherical_map<double>, spherical_inverse, 0.05, 0.95, 0.1, 0.9);
  expect_tangents_match_inverse(cylindrical_map<double>, cylindrical_inverse, 0.05, 0.95, 0.2, 0.8);
  expect_tangents_match_inverse(planar_map<double>, planar_inverse, 0.3, 0.7, 0.3, 0.7);
  expect_tangents_match_inverse(cube_map<double>, cube_pos_z_inverse, 0.1, 0.9, 0.1, 0.9);
}

TEST(FunctionalMaps, TangentsAreSingularWhereTheMapDegenerates) {
  // Planar map on a surface whose normal ⊥ z (§11.5's flag); NaN normal.
  const auto m = planar_map(Vec3<double>(0.2, 0.3, 0));
  EXPECT_EQ(tangents_from_map(m.duv_dxyz, Vec3<double>(1, 0, 0)).status, Status::singular);
  EXPECT_EQ(tangents_from_map(m.duv_dxyz, Vec3<double>(0, 0, 0)).status, Status::singular);
  EXPECT_EQ(tangents_from_map(m.duv_dxyz, Vec3<double>(0, 0, 1)).status, Status::ok);
  const auto bad =
      tangents_from_map(m.duv_dxyz, Vec3<double>(std::numeric_limits<double>::quiet_NaN(), 0, 1));
  EXPECT_EQ(bad.status, Status::non_finite_input);
  EXPECT_EQ(bad.tangents, Mat23<double>::Zero());
}

TEST(FunctionalMaps, TheCubeMapOfATinyPointIsExactOrNotValid) {
  // uv is scale-invariant and ∂uv/∂x scales as 1/|x|: at |x| = 1e-161 (where |x|² underflows)
  // both are exact multiples of the unit point's; below ~1e-308 the derivative overflows and
  // the sample says so instead of holding inf.
  const Vec3<double> unit(0.3, -1, 0.55);
  const MapSample<double> one = cube_map(unit);
  ASSERT_TRUE(one.valid());
  const double s = 1e-161;
  const MapSample<double> tiny = cube_map<double>(unit * s);
  ASSERT_TRUE(tiny.valid());
  EXPECT_EQ(tiny.face, one.face);
  EXPECT_NEAR(tiny.uv(0), one.uv(0), 1e-15);
  EXPECT_NEAR(tiny.uv(1), one.uv(1), 1e-15);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(tiny.duv_dxyz(r, c) * s, one.duv_dxyz(r, c), 1e-14);
  const MapSample<double> denormal = cube_map<double>(unit * 1e-320);
  EXPECT_FALSE(denormal.valid());
  EXPECT_TRUE(denormal.duv_dxyz.allFinite() && denormal.uv.allFinite());
}

}  // namespace
}  // namespace dgtex
