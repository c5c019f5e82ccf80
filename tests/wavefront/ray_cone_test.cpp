// Ray cones against independent values: the camera's cone against the closed-form pixel angle;
// each event against the library's ray differentials (Igehy's exact laws), where an isotropic
// cone is exact — normal incidence on a sphere, any incidence on a plane, where the cone's width
// and spread are the geometric means of the differentials' two principal magnitudes; the cone's
// ellipse on a tilted plane against its closed form; the isotropic J against Ray Tracing Gems'
// w/|n·d|; and every status.
#include "dgtex/wavefront/ray_cone.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

template <class S>
class RayConeTest : public ::testing::Test {};
TYPED_TEST_SUITE(RayConeTest, test::Scalars);

/// The interface of a sphere of radius r at point p, normal n facing the ray; convex towards
/// the ray (W = (I − nᵀn)/r, the normal turning away) or concave (−W).
template <class S>
Interface<S> sphere_interface(const Vec3<S>& p, const Vec3<S>& n, S r, bool convex) {
  Interface<S> s;
  s.position = p;
  s.normal = n;
  s.dndx = (Mat3<S>::Identity() - n.transpose() * n) / (convex ? r : -r);
  s.status = Status::ok;
  return s;
}

/// (det M Mᵀ)^¼ of a 2×3 whose rows lie in one plane: the geometric mean of its two principal
/// magnitudes.
template <class S>
S geometric_mean(const Mat23<S>& m) {
  return std::pow(std::abs((m * m.transpose()).determinant()), S(0.25));
}

/// The rows of X projected onto the plane ⊥ d: the footprint as the onward ray sees it.
template <class S>
Mat23<S> across(const Mat23<S>& x, const Vec3<S>& d) {
  return x - (x * d.transpose()) * d;
}

TYPED_TEST(RayConeTest, TheCamerasConeIsThePixelAtTheImageCentre) {
  using S = TypeParam;
  const S fov = S(0.7);
  const auto persp =
      look_at_perspective<S>(Vec3<S>(0, 1, 5), Vec3<S>(0, 0, 0), Vec3<S>(0, 1, 0), fov, 640, 360);
  ASSERT_TRUE(persp);
  const RayCone<S> c = camera_ray_cone(*persp);
  ASSERT_TRUE(c.valid());
  const double angle = 2 * std::tan(double(fov) / 2) / 360;  // one pixel, radians
  EXPECT_NEAR(c.spread, angle, angle * test::tolerance<S>(1e-12, 2e-5));
  // The camera's rays start on the near plane (0.01 from the eye): the cone is a pixel wide there.
  EXPECT_NEAR(c.width, 0.01 * angle, 0.01 * angle * test::tolerance<S>(1e-9, 1e-4));
  const auto ortho =
      look_at_orthographic<S>(Vec3<S>(0, 1, 5), Vec3<S>(0, 0, 0), Vec3<S>(0, 1, 0), S(3), 640, 360);
  ASSERT_TRUE(ortho);
  const RayCone<S> o = camera_ray_cone(*ortho);
  EXPECT_NEAR(o.width, 3.0 / 360, test::tolerance<S>(1e-12, 1e-7));
  EXPECT_NEAR(o.spread, 0, 1e-6);
  // Transfer: the width grows by the spread; a non-finite distance is reported.
  const RayCone<S> t = transfer(c, S(7));
  EXPECT_NEAR(t.width, c.width + 7 * c.spread, test::tolerance<S>(1e-12, 1e-8));
  EXPECT_EQ(t.spread, c.spread);
  EXPECT_EQ(transfer(c, std::numeric_limits<S>::infinity()).status, Status::non_finite_input);
}

TYPED_TEST(RayConeTest, AtNormalIncidenceOnASphereEventsAreTheDifferentials) {
  using S = TypeParam;
  const S tol = S(test::tolerance<S>(1e-12, 2e-5));
  const Vec3<S> d(0, 0, -1), p(0, 0, 0), n(0, 0, 1);
  int checked = 0;
  for (const bool convex : {true, false})
    for (const S r : {S(0.5), S(2), S(30)})
      for (const S width : {S(0.01), S(-0.004)})
        for (const S spread : {S(0.002), S(-0.003), S(0)}) {
          SCOPED_TRACE(testing::Message() << "convex " << convex << " r " << r << " width " << width
                                          << " spread " << spread);
          const RayCone<S> c{width, spread};
          const Interface<S> s = sphere_interface(p, n, r, convex);
          // The cone as differentials: X = |w|[e1; e2], Dd = spread [e1; e2]; a cone of
          // negative width is the same bundle with its rays crossed, Dd's sign relative to X.
          RayDifferentials<S> rd = cone_differentials(c, p, d);
          if (width < 0) rd.ddirection_dij = -rd.ddirection_dij;
          const auto signed_spread = [&](const RayDifferentials<S>& o) {
            // Along X's first row: the rate the bundle opens, per unit of X.
            const Vec3<S> x = o.dorigin_dij.row(0), dd = o.ddirection_dij.row(0);
            return dd.dot(x) / x.norm() * (width < 0 ? S(-1) : S(1));
          };
          const RayCone<S> rc = reflect(c, s, d);
          const RayDifferentials<S> rr = reflect(rd, s);
          ASSERT_TRUE(rc.valid() && rr.valid());
          EXPECT_NEAR(rc.width, width, tol);
          EXPECT_NEAR(geometric_mean(across(rr.dorigin_dij, rr.direction)), std::abs(width), tol);
          EXPECT_NEAR(rc.spread, signed_spread(rr), tol);
          for (const S eta : {S(1.5), S(1 / 1.33)}) {
            const RayCone<S> tc = refract(c, s, d, S(1), eta);
            const RayDifferentials<S> tr = refract(rd, s, S(1), eta);
            ASSERT_TRUE(tc.valid() && tr.valid());
            EXPECT_NEAR(tc.width, width, tol);
            EXPECT_NEAR(tc.spread, signed_spread(tr), tol);
          }
          ++checked;
        }
  EXPECT_EQ(checked, 36);
}

TYPED_TEST(RayConeTest, OnAPlaneAtAnyIncidenceEventsAreTheDifferentialsGeometricMeans) {
  using S = TypeParam;
  const S tol = S(test::tolerance<S>(1e-12, 2e-5));
  Interface<S> plane;
  plane.normal = Vec3<S>(0, 0, 1);
  plane.status = Status::ok;
  for (const double angle : {0.0, 0.3, 0.8, 1.2}) {
    SCOPED_TRACE(testing::Message() << "incidence " << angle);
    const Vec3<S> d = Vec3<S>(S(std::sin(angle)), 0, S(-std::cos(angle)));
    const RayCone<S> c{S(0.01), S(0.002)};
    const RayDifferentials<S> rd = cone_differentials(c, plane.position, d);
    const RayCone<S> rc = reflect(c, plane, d);
    const RayDifferentials<S> rr = reflect(rd, plane);
    EXPECT_NEAR(rc.width, geometric_mean(across(rr.dorigin_dij, rr.direction)), tol);
    EXPECT_NEAR(rc.spread, geometric_mean(rr.ddirection_dij), tol);
    for (const S eta : {S(1.5), S(1 / 1.5)}) {
      const RayCone<S> tc = refract(c, plane, d, S(1), eta);
      const RayDifferentials<S> tr = refract(rd, plane, S(1), eta);
      if (!tr.valid()) {  // beyond the critical angle
        EXPECT_EQ(tc.status, Status::total_internal_reflection);
        continue;
      }
      EXPECT_NEAR(tc.width, geometric_mean(across(tr.dorigin_dij, tr.direction)), tol);
      EXPECT_NEAR(tc.spread, geometric_mean(tr.ddirection_dij), tol);
    }
  }
}

TYPED_TEST(RayConeTest, TheConesEllipseAndTheIsotropicCircleOnATiltedPlane) {
  using S = TypeParam;
  const S tol = S(test::tolerance<S>(1e-12, 1e-5));
  // The plane z = 0 with (u, v) = (x, y); the cone arrives at θ from the normal, in the xz-plane.
  Mat23<S> tangents;
  tangents << 1, 0, 0, 0, 1, 0;
  const Vec3<S> n(0, 0, 1), x(S(0.3), S(-0.2), 0);
  for (const double theta : {0.0, 0.5, 1.0, 1.4}) {
    SCOPED_TRACE(testing::Message() << "theta " << theta);
    const Vec3<S> d(S(std::sin(theta)), 0, S(-std::cos(theta)));
    const S w = S(0.02);
    const RayCone<S> c{w, S(0.001)};
    const TextureJacobian<S> j = jacobian_at_hit(cone_differentials(c, x, d), x, n, tangents);
    ASSERT_TRUE(j.valid());
    // The circle of diameter w ⊥ d on the plane: axes w/cos θ (in the plane of incidence) and w.
    const Eigen::JacobiSVD<Mat2<S>> svd(j.duv_dij);
    EXPECT_NEAR(svd.singularValues()(0), w / S(std::cos(theta)), tol * (1 + 1 / std::cos(theta)));
    EXPECT_NEAR(svd.singularValues()(1), w, tol);
    // Ray Tracing Gems' isotropic cone: a circle of diameter w/|n·d|.
    const TextureJacobian<S> iso = isotropic_cone_jacobian(j, d, n);
    ASSERT_TRUE(iso.valid());
    EXPECT_NEAR(iso.duv_dij(0, 0), w / S(std::cos(theta)), tol * (1 + 1 / std::cos(theta)));
    EXPECT_EQ(iso.duv_dij(0, 1), 0);
    EXPECT_EQ(iso.duv_dij(0, 0), iso.duv_dij(1, 1));
  }
}

TYPED_TEST(RayConeTest, EveryFailureSaysWhy) {
  using S = TypeParam;
  const Vec3<S> d = Vec3<S>(S(0.9), 0, S(-0.1)).normalized();
  Interface<S> plane;
  plane.normal = Vec3<S>(0, 0, 1);
  plane.status = Status::ok;
  const RayCone<S> c{S(0.01), S(0.001)};
  EXPECT_EQ(refract(c, plane, d, S(1.5), S(1)).status, Status::total_internal_reflection);
  EXPECT_EQ(refract(c, plane, d, S(1), S(-1)).status, Status::invalid_parameter);
  EXPECT_EQ(refract(c, plane, d, S(1), std::numeric_limits<S>::quiet_NaN()).status,
            Status::invalid_parameter);
  EXPECT_EQ(reflect(c, plane, Vec3<S>(1, 0, 0)).status, Status::edge_on);  // grazing
  Interface<S> bad = plane;
  bad.status = Status::degenerate_tangents;
  EXPECT_EQ(reflect(c, bad, d).status, Status::degenerate_tangents);
  EXPECT_EQ(refract(c, bad, d, S(1), S(1.5)).status, Status::degenerate_tangents);
  // An invalid cone stays so, and its differentials say why.
  RayCone<S> lost = c;
  lost.status = Status::focus;
  EXPECT_EQ(transfer(lost, S(1)).status, Status::focus);
  EXPECT_EQ(reflect(lost, plane, d).status, Status::focus);
  const Vec3<S> zero = Vec3<S>::Zero();
  EXPECT_EQ(cone_differentials(lost, zero, d).status, Status::focus);
  EXPECT_EQ(cone_differentials(c, zero, zero).status, Status::non_finite_input);
  // Overflow is non_finite_result, never an inf marked valid.
  const RayCone<S> huge{std::numeric_limits<S>::max(), std::numeric_limits<S>::max()};
  EXPECT_EQ(transfer(huge, S(10)).status, Status::non_finite_result);
  TextureJacobian<S> j;
  j.duv_dij = Mat2<S>::Identity();
  j.status = Status::ok;
  EXPECT_EQ(isotropic_cone_jacobian(j, Vec3<S>(1, 0, 0), Vec3<S>(0, 0, 1)).status, Status::edge_on);
}

}  // namespace
}  // namespace dgtex
