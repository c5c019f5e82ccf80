// The specular event laws and special cases (§12): reflection and refraction directions against
// the law of reflection and Snell's law (and the seed's OCR'd refraction shown wrong); the
// starts (pinhole −1/d); transfer into a focus reported; normal incidence on a spherical mirror
// against the mirror equation; the area law det(I − dQ) = K(0)/K(d); the robust principal axes
// where the seed's eigenvector formula divides 0/0; total internal reflection and grazing
// reported by both representations.
#include <gtest/gtest.h>

#include <numbers>

#include "dgtex/geometry/implicit_surfaces.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "dgtex/wavefront/wavefront_tracing.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

Vec3<double> random_unit(std::mt19937_64& g) {
  Vec3<double> v;
  do
    v = test::uniform_vector<3>(g, -1, 1);
  while (v.norm() > 1 || v.norm() < 0.1);
  return v.normalized();
}

template <class S>
class SpecularEventsTest : public ::testing::Test {};
TYPED_TEST_SUITE(SpecularEventsTest, test::Scalars);

TYPED_TEST(SpecularEventsTest, DirectionsObeyTheLaws) {
  using S = TypeParam;
  const S tol = S(test::tolerance<S>(1e-14, 2e-6));
  auto g = test::rng(311);
  double ocr_worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const Vec3<S> n = random_unit(g).cast<S>();
    Vec3<S> d = random_unit(g).cast<S>();
    if (d.dot(n) > 0) d = -d;
    const Vec3<S> r = reflect_direction(d, n);
    EXPECT_NEAR(r.norm(), 1, tol);
    EXPECT_NEAR(r.dot(n), -d.dot(n), tol);   // equal angles
    EXPECT_NEAR(r.dot(d.cross(n)), 0, tol);  // coplanar
    for (S mu : {S(1 / 1.5), S(1.5), S(1 / 2.4)}) {
      const auto t = refract_direction(d, n, S(1), S(1) / mu);
      const S sin_i = d.cross(n).norm();
      if (mu * sin_i > S(1) + tol) {
        EXPECT_FALSE(t.valid);  // total internal reflection
        continue;
      }
      if (mu * sin_i > S(1) - tol) continue;  // at the critical angle to rounding
      ASSERT_TRUE(t.valid);
      EXPECT_NEAR(t.direction.norm(), 1, tol);
      EXPECT_NEAR(t.direction.cross(n).norm(), mu * sin_i, 4 * tol);  // Snell
      EXPECT_NEAR(t.direction.dot(d.cross(n)), 0, tol);
      EXPECT_LT(t.direction.dot(n), 0);  // onward, through the surface
      // The seed as OCR'd, n_t = n_i + (cos θ_i − √…) n_s (μ and γ lost), breaks Snell.
      const S cos_i = -d.dot(n);
      const Vec3<S> ocr = d + (cos_i - std::sqrt(1 + mu * mu * (cos_i * cos_i - 1))) * n;
      ocr_worst =
          std::max(ocr_worst, double(std::abs(ocr.normalized().cross(n).norm() - mu * sin_i)));
    }
  }
  EXPECT_GT(ocr_worst, 0.1);  // formulas.md [12-refract-ocr]: 0.57 on its sample
}

Wavefront<double> wave(const Vec3<double>& origin, const Vec3<double>& d, Mat2<double> q) {
  Wavefront<double> w;
  w.position = origin;
  w.direction = d.normalized();
  w.e1 = (std::abs(w.direction(0)) < 0.9 ? Vec3<double>(1, 0, 0) : Vec3<double>(0, 1, 0))
             .cross(w.direction)
             .normalized();
  w.e2 = w.direction.cross(w.e1);
  w.q = q;
  w.status = Status::ok;
  return w;
}

TEST(SpecularEvents, TransferIntoAFocusIsReported) {
  // A converging wavefront κ = +1/2 focuses after distance 2: 1 − dκ = 0.
  const Wavefront<double> w = wave(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1),
                                   Mat2<double>(Mat2<double>::Identity() * 0.5));
  EXPECT_EQ(transfer(w, 2.0).status, Status::focus);
  EXPECT_EQ(transfer(w, 2.0 * (1 + 1e-17)).status, Status::focus);
  const auto before = transfer(w, 1.0);
  ASSERT_TRUE(before.valid());
  EXPECT_NEAR(before.q(0, 0), 1, 1e-15);  // κ/(1 − dκ) = 0.5/0.5
  const auto past = transfer(w, 4.0);     // diverging again from the focus, 2 behind
  EXPECT_NEAR(past.q(0, 0), -0.5, 1e-15);
  // An astigmatic wavefront focuses in one direction only.
  Mat2<double> q;
  q << 0.5, 0, 0, -0.25;
  EXPECT_EQ(transfer(wave(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), q), 2.0).status,
            Status::focus);
}

TEST(SpecularEvents, AreaLawHolds) {
  // det(I − dQ) = K(0)/K(d) for any symmetric Q (formulas.md [12-area-K]).
  auto g = test::rng(312);
  for (int k = 0; k < 1000; ++k) {
    Mat2<double> q;
    q << test::uniform(g, -1, 1), test::uniform(g, -1, 1), 0, test::uniform(g, -1, 1);
    q(1, 0) = q(0, 1);
    const Wavefront<double> w = wave(Vec3<double>(0, 0, 0), random_unit(g), q);
    const double d = test::uniform(g, -0.4, 0.4);
    const auto wd = transfer(w, d);
    ASSERT_TRUE(wd.valid());
    if (std::abs(wd.q.determinant()) < 1e-6) continue;
    EXPECT_NEAR(area_ratio(w, d), q.determinant() / wd.q.determinant(), 1e-10);
  }
}

TEST(SpecularEvents, NormalIncidenceOnASphericalMirror) {
  // A plane wave meeting a convex mirror of radius R head-on leaves diverging from the virtual
  // focus R/2 behind it: κ = −2/R in every direction (the mirror equation), whatever u′ is.
  const double radius = 2;
  const Neighborhood<double> nb = neighborhood(Sphere<double>{radius}, 0.0, 0.5);  // (R, 0, 0)
  const Wavefront<double> plane =
      wave(Vec3<double>(radius, 0, 0), Vec3<double>(-1, 0, 0), Mat2<double>::Zero());
  const Interface<double> s = facing_interface(nb, plane.direction);
  const auto r = reflect(plane, s);
  ASSERT_TRUE(r.valid());
  EXPECT_LT((r.q - Mat2<double>(Mat2<double>::Identity() * (-2 / radius))).norm(), 1e-14);
  EXPECT_LT((r.direction - Vec3<double>(1, 0, 0)).norm(), 1e-15);
  // The same through ray differentials: X = 0.01·frame, Dd = 0 (a plane wave).
  RayDifferentials<double> rd;
  rd.origin = plane.position;
  rd.direction = plane.direction;
  rd.dorigin_dij << plane.e1 * 0.01, plane.e2 * 0.01;
  rd.status = Status::ok;
  const auto out = reflect(rd, s);
  ASSERT_TRUE(out.valid());
  const Wavefront<double> from_rd = wavefront_from_differentials(out);
  EXPECT_LT((from_rd.q - Mat2<double>(Mat2<double>::Identity() * (-2 / radius))).norm(), 1e-12);
}

TEST(SpecularEvents, PrincipalAxesAreRobustWhereTheSeedDividesZeroByZero) {
  // Q_uv = 0 with Q_uu > Q_vv (and the reverse): the seed's w₁ (resp. w₂) is 0/0.
  for (double sign : {1.0, -1.0}) {
    Mat2<double> q;
    q << 0.3 * sign, 0, 0, -0.3 * sign;
    const Wavefront<double> w = wave(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), q);
    const auto a = principal_axes(w);
    EXPECT_DOUBLE_EQ(a.kappa1, 0.3);
    EXPECT_DOUBLE_EQ(a.kappa2, -0.3);
    EXPECT_NEAR(std::abs(a.axis1.dot(sign > 0 ? w.e1 : w.e2)), 1, 1e-15);
    EXPECT_TRUE(a.axis1.allFinite() && a.axis2.allFinite());
  }
  auto g = test::rng(313);
  for (int k = 0; k < 1000; ++k) {  // general Q: the axes diagonalize it
    Mat2<double> q;
    q << test::uniform(g, -1, 1), test::uniform(g, -1, 1), 0, test::uniform(g, -1, 1);
    q(1, 0) = q(0, 1);
    const Wavefront<double> w = wave(Vec3<double>(0, 0, 0), random_unit(g), q);
    const auto a = principal_axes(w);
    const Vec2<double> a1(a.axis1.dot(w.e1), a.axis1.dot(w.e2));
    EXPECT_LT((a1 * q - a.kappa1 * a1).norm(), 1e-12);
    EXPECT_NEAR(a.kappa1 + a.kappa2, q.trace(), 1e-12);
  }
}

TEST(SpecularEvents, TotalInternalReflectionAndGrazingAreReported) {
  const Neighborhood<double> nb = neighborhood(Plane<double>{}, 0.5, 0.5);  // z = 0, normal +z
  const Vec3<double> steep = Vec3<double>(1, 0, -0.5).normalized();         // 63° from −n
  const Wavefront<double> w = wave(Vec3<double>(0.5, 0.5, 0), steep, Mat2<double>::Zero());
  const Interface<double> s = facing_interface(nb, steep);
  EXPECT_EQ(refract(w, s, 1.5, 1.0).status, Status::total_internal_reflection);
  RayDifferentials<double> rd;
  rd.origin = w.position;
  rd.direction = steep;
  rd.dorigin_dij << 0.01, 0, 0, 0, 0.01, 0;
  rd.status = Status::ok;
  EXPECT_EQ(refract(rd, s, 1.5, 1.0).status, Status::total_internal_reflection);
  EXPECT_TRUE(refract(rd, s, 1.0, 1.5).valid());
  // Exactly grazing.
  const Vec3<double> graze(1, 0, 0);
  EXPECT_EQ(facing_interface(nb, graze).status, Status::edge_on);
  // A non-finite position, normal or W is not a valid interface (valid means finite; found by
  // the API fuzzer).
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3<double> p(0, 0, 0), n(0, 0, 1), d(0, 0.1, -1);
  const Mat3<double> zero = Mat3<double>::Zero();
  EXPECT_EQ(facing_interface<double>(Vec3<double>(inf, 0, 0), n, zero, d).status,
            Status::non_finite_input);
  EXPECT_EQ(facing_interface<double>(p, Vec3<double>(0, std::nan(""), 1), zero, d).status,
            Status::non_finite_input);
  EXPECT_EQ(facing_interface<double>(p, n, Mat3<double>::Constant(inf), d).status,
            Status::non_finite_input);
  EXPECT_TRUE(facing_interface<double>(p, n, zero, d).valid());
  const Interface<double> forced{nb.position, nb.normal, Mat3<double>::Zero(), Status::ok};
  RayDifferentials<double> g = rd;
  g.direction = graze;
  EXPECT_EQ(reflect(g, forced).status, Status::edge_on);
  EXPECT_EQ(reflect(wave(nb.position, graze, Mat2<double>::Zero()), forced).status,
            Status::edge_on);
}

TEST(SpecularEvents, CameraWavefrontStartsArePinned) {
  // From the camera's ray differentials: −1/d for a pinhole (see also tests/camera).
  const auto v =
      look_at_view<double>(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0, 1, 0));
  const Camera<double> cam = make_camera<double>(Mat4<double>::Identity(), *v,
                                                 perspective_projection<double>(1, 1, 0.5, 10),
                                                 screen_map<double>(100, 100), 100, 100);
  const auto r = camera_ray_differentials(cam, Vec2<double>(70, 20));
  const Wavefront<double> w = wavefront_from_differentials(r);
  const double d = r.origin.norm();  // the eye is at the origin
  EXPECT_LT((w.q + Mat2<double>::Identity() / d).norm(), 1e-12);
  EXPECT_LT((transfer(w, 3.0).q + Mat2<double>::Identity() / (d + 3)).norm(), 1e-12);
}

}  // namespace
}  // namespace dgtex

namespace dgtex {
namespace {

TEST(SpecularEvents, ImplicitAndParametricInterfacesAgree) {
  // The Monge-frame W of an implicit torus equals the parametric torus's on the tangent plane,
  // so both give the same reflected wavefront.
  auto g = test::rng(314);
  const Torus<double> torus;
  const ImplicitTorus<double> implicit;
  for (int k = 0; k < 1000; ++k) {
    const Vec2<double> uv = test::uniform_vector<2>(g, 0, 1);
    const Neighborhood<double> p = neighborhood(torus, uv(0), uv(1));
    const Neighborhood<double> f = implicit_neighborhood(implicit, p.position);
    Vec3<double> d = random_unit(g);
    if (std::abs(d.dot(p.normal)) < 0.2) continue;
    const Interface<double> sp = facing_interface(p, d), sf = facing_interface(f, d);
    const Mat3<double> proj = Mat3<double>::Identity() - sp.normal.transpose() * sp.normal;
    ASSERT_LT((proj * (sp.dndx - sf.dndx) * proj).norm(), 1e-9 * (1 + sp.dndx.norm()));
    Mat2<double> q;
    q << 0.2, 0.05, 0.05, -0.1;
    const Wavefront<double> w = wave(p.position, d, q);
    const auto a = reflect(w, sp), b = reflect(w, sf);
    ASSERT_TRUE(a.valid() && b.valid());
    ASSERT_LT((a.q - b.q).norm(), 1e-9 * (1 + a.q.norm()));
  }
}

TEST(RayDifferentialBadInput, AdvancingByANonFiniteDistanceIsNotValid) {
  RayDifferentials<double> r;
  r.direction = Vec3<double>(0, 0, 1);
  r.dorigin_dij << 1, 0, 0, 0, 1, 0;
  r.ddirection_dij << 0.1, 0, 0, 0, 0.1, 0;
  r.status = Status::ok;
  for (const double t : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const RayDifferentials<double> a = advance(r, t);
    EXPECT_EQ(a.status, Status::non_finite_input);
    EXPECT_TRUE(a.origin.allFinite() && a.dorigin_dij.allFinite());
  }
  EXPECT_EQ(advance(r, 1e308 * 10.0 / 10.0 * 1e10).status, Status::non_finite_input);  // inf
  r.ddirection_dij(0, 0) = 1e300;
  EXPECT_EQ(advance(r, 1e300).status, Status::non_finite_result);  // X + t Dd overflows
  const RayDifferentials<double> moved = advance(r, 2.0);
  EXPECT_TRUE(moved.valid());
  EXPECT_EQ(moved.origin, Vec3<double>(0, 0, 2));
  // A ray without differentials still moves, its status kept (the renderer's onward rays).
  RayDifferentials<double> bare = r;
  bare.status = Status::no_derivatives;
  EXPECT_EQ(advance(bare, 3.0).origin, Vec3<double>(0, 0, 3));
  EXPECT_EQ(advance(bare, 3.0).status, Status::no_derivatives);
}

}  // namespace
}  // namespace dgtex
