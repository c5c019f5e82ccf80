// The Neighborhood of parametric surfaces, each quantity against an independent computation:
//  - closed forms (sphere, cylinder, cone, torus, plane, hyperbolic paraboloid);
//  - central finite differences of the normal field: Weingarten ∂n/∂(u,v) = −D G⁻¹ T, and
//    Rodrigues' formula dn = −κ dx along each principal direction (≥ 10³ cases per surface);
//  - Eigen's generalized eigen-solver for D u̇ = κ G u̇;
//  - the normal deviation ½ s² u̇Du̇ᵀ (formulas.md §1.7: the seed omits the ½).
// float results are checked against the same double references with float tolerances.
#include "dgtex/geometry/neighborhood.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "geometry/all_surfaces.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;

template <class S>
class NeighborhoodTest : public ::testing::Test {};
TYPED_TEST_SUITE(NeighborhoodTest, test::Scalars);

// ---------------------------------------------------------------- closed forms

/// Runs `check(nb, u, v)` at 1000 seeded points of `surface` in S.
template <class S, class Surface, class Check>
void at_random_points(const Surface& surface, double v_lo, double v_hi, Check&& check) {
  auto g = test::rng(11);
  for (int i = 0; i < 1000; ++i) {
    const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, v_lo, v_hi));
    const Neighborhood<S> nb = neighborhood(surface, u, v);
    ASSERT_TRUE(nb.valid()) << to_string(nb.status) << " at u=" << u << " v=" << v;
    check(nb, double(u), double(v));
  }
}

TYPED_TEST(NeighborhoodTest, SphereClosedForms) {
  using S = TypeParam;
  const double R = 2.5, tol = test::tolerance<S>(1e-12, 2e-5) / R;
  at_random_points<S>(Sphere<S>{S(R)}, 0.02, 0.98, [&](const auto& nb, double, double) {
    EXPECT_NEAR(nb.gaussian_curvature, 1 / (R * R), tol / R);
    EXPECT_NEAR(nb.mean_curvature, -1 / R, tol);  // outward normal: κ = −1/R
    EXPECT_NEAR(nb.kappa1, -1 / R, tol);
    EXPECT_NEAR(nb.kappa2, -1 / R, tol);
    EXPECT_LT(test::relative_error(nb.normal, (nb.position / S(R)).eval()),
              test::tolerance<S>(1e-14, 1e-6));
  });
}

TYPED_TEST(NeighborhoodTest, CylinderClosedForms) {
  using S = TypeParam;
  const double r = 0.7, tol = test::tolerance<S>(1e-12, 2e-5) / r;
  at_random_points<S>(Cylinder<S>{S(r), S(3)}, 0, 1, [&](const auto& nb, double, double) {
    EXPECT_NEAR(nb.gaussian_curvature, 0, tol / r);
    EXPECT_NEAR(nb.mean_curvature, -1 / (2 * r), tol);
    EXPECT_NEAR(nb.kappa1, 0, tol);
    EXPECT_NEAR(nb.kappa2, -1 / r, tol);
    EXPECT_NEAR(std::abs(nb.direction1(2)), 1, test::tolerance<S>(1e-12, 1e-5));  // the axis
  });
}

TYPED_TEST(NeighborhoodTest, ConeClosedForms) {
  using S = TypeParam;
  const double r = 1.5, h = 2;
  at_random_points<S>(Cone<S>{S(r), S(h)}, 0, 0.95, [&](const auto& nb, double, double v) {
    const double rho = (1 - v) * r;
    const double around = -h / (rho * std::hypot(h, r));  // circle of radius ρ, tilted normal
    const double tol = test::tolerance<S>(1e-12, 2e-5) * std::abs(around);
    EXPECT_NEAR(nb.gaussian_curvature, 0, tol * std::abs(around));
    EXPECT_NEAR(nb.kappa1, 0, tol);
    EXPECT_NEAR(nb.kappa2, around, tol);
    EXPECT_NEAR(nb.mean_curvature, around / 2, tol);
  });
}

TYPED_TEST(NeighborhoodTest, TorusClosedForms) {
  using S = TypeParam;
  const double R = 3, r = 1, tol = test::tolerance<S>(1e-12, 2e-5);
  at_random_points<S>(Torus<S>{S(R), S(r)}, 0, 1, [&](const auto& nb, double, double v) {
    const double c = std::cos(2 * kPi * v);
    // Outward normal: κ_around = −cos ψ/(R + r cos ψ) ≥ κ_tube = −1/r.
    EXPECT_NEAR(nb.kappa1, -c / (R + r * c), tol);
    EXPECT_NEAR(nb.kappa2, -1 / r, tol);
    EXPECT_NEAR(nb.gaussian_curvature, c / (r * (R + r * c)), tol);
    EXPECT_NEAR(nb.mean_curvature, -(R + 2 * r * c) / (2 * r * (R + r * c)), tol);
    // Flipped to the inward normal these are the textbook κ1 = 1/r, κ2 = cos ψ/(R + r cos ψ).
    const auto in = flip_orientation(nb);
    EXPECT_NEAR(in.kappa1, 1 / r, tol);
    EXPECT_NEAR(in.kappa2, c / (R + r * c), tol);
    EXPECT_NEAR(in.gaussian_curvature, nb.gaussian_curvature, 0);
  });
}

TYPED_TEST(NeighborhoodTest, HyperbolicParaboloidClosedForms) {
  using S = TypeParam;
  // The default bilinear patch is z = xy over (x, y) = (u, v).
  const double tol = test::tolerance<S>(1e-12, 2e-5);
  at_random_points<S>(BilinearPatch<S>{}, 0, 1, [&](const auto& nb, double u, double v) {
    const double w = 1 + u * u + v * v;
    EXPECT_NEAR(nb.gaussian_curvature, -1 / (w * w), tol);
    EXPECT_NEAR(nb.mean_curvature, -u * v / std::pow(w, 1.5), tol);
  });
}

TYPED_TEST(NeighborhoodTest, PlaneIsFlat) {
  using S = TypeParam;
  at_random_points<S>(Plane<S>{}, 0, 1, [&](const auto& nb, double u, double v) {
    EXPECT_EQ(nb.normal, Vec3<S>(0, 0, 1));
    EXPECT_EQ(nb.kappa1, S(0));
    EXPECT_EQ(nb.kappa2, S(0));
    EXPECT_EQ(nb.gaussian_curvature, S(0));
    EXPECT_EQ(nb.metric, Mat2<S>::Identity());
    EXPECT_NEAR(nb.position(0), u, 1e-7);
    EXPECT_NEAR(nb.position(1), v, 1e-7);
  });
}

// ------------------------------------------------------- finite differences

/// The double-precision normal field of a surface, for differencing.
template <class Surface>
auto normal_field(const Surface& s) {
  return [&s](double u, double v) { return neighborhood(s, u, v).normal; };
}

TYPED_TEST(NeighborhoodTest, WeingartenMatchesFiniteDifferencesOfTheNormal) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-7, 2e-4);
  test::for_each_surface<S>(
      [&](const char* name, const auto& surf, const auto& ref, double lo, double hi) {
        const auto n = normal_field(ref);
        auto g = test::rng(21);
        for (int i = 0; i < 1000; ++i) {
          const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, lo, hi));
          const double ud = u, vd = v;
          Mat23<double> fd;
          fd << test::derivative([&](double t) { return n(ud + t, vd); }),
              test::derivative([&](double t) { return n(ud, vd + t); });
          const Neighborhood<S> nb = neighborhood(surf, u, v);
          ASSERT_TRUE(nb.valid()) << name;
          const double scale = std::max(fd.norm(), 1e-9);
          ASSERT_LE((normal_derivatives(nb).template cast<double>() - fd).norm() / scale, tol)
              << name << " u=" << u << " v=" << v;
        }
      });
}

TYPED_TEST(NeighborhoodTest, NormalGradientMatchesFiniteDifferencesAlongEveryTangent) {
  // W = ∂n/∂x on the tangent plane: for a tangent direction t = a x_u + b x_v, t·W is the
  // derivative of n along the curve (u + a s, v + b s), by central differences; and W maps the
  // normal to zero (no normal component of dx exists on the surface).
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-7, 3e-4);
  test::for_each_surface<S>([&](const char* name, const auto& surf, const auto& ref, double lo,
                                double hi) {
    const auto n = normal_field(ref);
    auto g = test::rng(23);
    for (int i = 0; i < 300; ++i) {
      const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, lo, hi));
      const double a = test::uniform(g, -1, 1), b = test::uniform(g, -1, 1);
      const double ud = u, vd = v;
      const Vec3<double> fd = test::derivative([&](double s) { return n(ud + a * s, vd + b * s); });
      const Neighborhood<S> nb = neighborhood(surf, u, v);
      ASSERT_TRUE(nb.valid()) << name;
      const Mat3<double> w = normal_gradient(nb).template cast<double>();
      const Mat23<double> t = nb.tangents.template cast<double>();
      const Vec3<double> along = a * t.row(0) + b * t.row(1);
      const double scale = std::max(fd.norm(), 1e-9);
      ASSERT_LE((along * w - fd).norm() / scale, tol) << name << " u=" << u << " v=" << v;
      ASSERT_LE((nb.normal.template cast<double>() * w).norm(), tol * std::max(w.norm(), 1.0))
          << name;
      // G⁻¹ against Eigen's inverse of the metric.
      const Mat2<double> gi = inverse_metric(nb).template cast<double>();
      ASSERT_LE((gi - (t * t.transpose()).inverse()).norm(), tol * gi.norm()) << name;
    }
  });
}

TYPED_TEST(NeighborhoodTest, NormalFieldNeighborhoodOfASphereIsTheSphere) {
  // A sphere known only by its tangents and the normal field n = x/R (∂n/∂u = x_u/R): the
  // neighbourhood from the normal field equals the one from second derivatives; for the inward
  // field the normal turns inward and every curvature sign with it (K kept).
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-12, 2e-5);
  const double R = 1.7;
  const Sphere<S> sphere{S(R)};
  auto g = test::rng(24);
  for (int i = 0; i < 1000; ++i) {
    const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, 0.03, 0.97));
    const SurfaceDerivatives<S> d = sphere.derivatives(u, v);
    const Neighborhood<S> ref = neighborhood_from_derivatives(d, Vec2<S>(u, v));
    Mat23<S> t, dn;
    t << d.dpdu, d.dpdv;
    dn = t / S(R);
    const Vec3<S> out = d.position / S(R);
    const Neighborhood<S> nb =
        neighborhood_from_normal_field(d.position, Vec2<S>(u, v), t, dn, out);
    ASSERT_TRUE(nb.valid()) << to_string(nb.status);
    EXPECT_NEAR(double(nb.gaussian_curvature), 1 / (R * R), tol);
    EXPECT_NEAR(double(nb.mean_curvature), -1 / R, tol);
    EXPECT_LE((nb.normal - ref.normal).norm(), S(tol));
    EXPECT_LE((nb.curvature - ref.curvature).norm(), S(tol * (1 + ref.curvature.norm())));
    EXPECT_FALSE(nb.flipped);
    // The inward field n = −x/R has ∂n/∂(u,v) = −T/R.
    const Neighborhood<S> in =
        neighborhood_from_normal_field(d.position, Vec2<S>(u, v), t, Mat23<S>(-dn), Vec3<S>(-out));
    ASSERT_TRUE(in.valid());
    EXPECT_TRUE(in.flipped);
    EXPECT_LE((in.normal + ref.normal).norm(), S(tol));
    EXPECT_NEAR(double(in.mean_curvature), 1 / R, tol);
    EXPECT_NEAR(double(in.gaussian_curvature), 1 / (R * R), tol);
  }
}

TEST(NeighborhoodTest, NormalFieldNeighborhoodSaysWhyItIsInvalid) {
  const Vec3<double> x(0, 0, 0), side(0, 0, 1);
  const Mat23<double> t = (Mat23<double>() << 1, 0, 0, 0, 1, 0).finished();
  const Mat23<double> dn = Mat23<double>::Zero();
  const auto flat = neighborhood_from_normal_field(x, Vec2<double>(0.5, 0.5), t, dn, side);
  ASSERT_TRUE(flat.valid());
  EXPECT_EQ(flat.gaussian_curvature, 0);
  const Mat23<double> collapsed = (Mat23<double>() << 1, 0, 0, 2, 0, 0).finished();
  const auto c = neighborhood_from_normal_field(x, Vec2<double>(0.5, 0.5), collapsed, dn, side);
  EXPECT_EQ(c.status, Status::degenerate_tangents);
  EXPECT_EQ(c.uv, Vec2<double>(0.5, 0.5));
  EXPECT_EQ(c.normal, Vec3<double>::Zero());
  Mat23<double> nan_dn = dn;
  nan_dn(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const auto n = neighborhood_from_normal_field(x, Vec2<double>(0.5, 0.5), t, nan_dn, side);
  EXPECT_EQ(n.status, Status::non_finite_input);
  EXPECT_TRUE(n.curvature.allFinite());
  EXPECT_EQ(inverse_metric(c), Mat2<double>::Zero());
  EXPECT_EQ(normal_gradient(c), Mat3<double>::Zero());
}

TYPED_TEST(NeighborhoodTest, PrincipalCurvaturesAndDirectionsSatisfyRodrigues) {
  // Along a principal direction d_k (unit, tangent), the normal turns as dn/ds = −κ_k d_k.
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-7, 2e-4);
  test::for_each_surface<S>(
      [&](const char* name, const auto& surf, const auto& ref, double lo, double hi) {
        const auto n = normal_field(ref);
        auto g = test::rng(22);
        for (int i = 0; i < 1000; ++i) {
          const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, lo, hi));
          const Neighborhood<S> nb = neighborhood(surf, u, v);
          ASSERT_TRUE(nb.valid()) << name;
          const double scale =
              std::max({std::abs(double(nb.kappa1)), std::abs(double(nb.kappa2)), 1e-9});
          const Neighborhood<double> nd = neighborhood(ref, double(u), double(v));
          for (int k = 0; k < 2; ++k) {
            const Vec3<S> dir = k == 0 ? nb.direction1 : nb.direction2;
            const double kappa = k == 0 ? nb.kappa1 : nb.kappa2;
            const Vec2<double> udot = parameter_direction(nd, dir.template cast<double>().eval());
            const Vec3<double> dn = test::derivative(
                [&](double t) { return n(double(u) + t * udot(0), double(v) + t * udot(1)); });
            ASSERT_LE((dn + kappa * dir.template cast<double>()).norm() / scale, tol)
                << name << " k=" << k << " u=" << u << " v=" << v;
          }
          EXPECT_NEAR(double(nb.direction1.norm()), 1, test::tolerance<S>(1e-14, 1e-6));
          EXPECT_NEAR(double(nb.direction1.dot(nb.normal)), 0, test::tolerance<S>(1e-14, 1e-6));
          EXPECT_GE(nb.kappa1, nb.kappa2);
        }
      });
}

TYPED_TEST(NeighborhoodTest, MetricAndNormalMatchFiniteDifferenceTangents) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-8, 2e-5);
  test::for_each_surface<S>(
      [&](const char* name, const auto& surf, const auto& ref, double lo, double hi) {
        auto g = test::rng(23);
        for (int i = 0; i < 1000; ++i) {
          const S u = S(test::uniform(g, 0, 1)), v = S(test::uniform(g, lo, hi));
          const double ud = u, vd = v;
          Mat23<double> t;
          t << test::derivative([&](double h) { return ref.position(ud + h, vd); }),
              test::derivative([&](double h) { return ref.position(ud, vd + h); });
          const Mat2<double> gram = t * t.transpose();
          const Vec3<double> n = t.row(0).cross(t.row(1)).normalized();
          const Neighborhood<S> nb = neighborhood(surf, u, v);
          ASSERT_LE((nb.metric.template cast<double>() - gram).norm() / gram.norm(), tol) << name;
          ASSERT_LE((nb.normal.template cast<double>() - n).norm(), tol) << name;
        }
      });
}

// ----------------------------------------------------- second method: Eigen

TEST(NeighborhoodTest, PrincipalCurvaturesMatchEigensGeneralizedEigenSolver) {
  test::for_each_surface<double>(
      [&](const char* name, const auto& surf, const auto&, double lo, double hi) {
        auto g = test::rng(31);
        for (int i = 0; i < 1000; ++i) {
          const Vec2<double> uv = test::uniform_box(g, {0, 1}, {lo, hi});
          const auto nb = neighborhood(surf, uv(0), uv(1));
          Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(nb.curvature, nb.metric);
          const double scale = std::max(std::abs(nb.kappa1) + std::abs(nb.kappa2), 1e-12);
          ASSERT_NEAR(es.eigenvalues()(0), nb.kappa2, 1e-11 * scale) << name;
          ASSERT_NEAR(es.eigenvalues()(1), nb.kappa1, 1e-11 * scale) << name;
          ASSERT_NEAR(nb.gaussian_curvature, nb.kappa1 * nb.kappa2, 1e-11 * scale * scale) << name;
          const double half_trace = 0.5 * (nb.metric.inverse() * nb.curvature).trace();
          ASSERT_NEAR(nb.mean_curvature, half_trace, 1e-11 * scale) << name;
          // The principal directions are the 3-D images of Eigen's eigenvectors.
          for (int k = 0; k < 2; ++k) {
            const Vec3<double> d =
                (es.eigenvectors().col(1 - k).transpose() * nb.tangents).normalized();
            const Vec3<double>& ours = k == 0 ? nb.direction1 : nb.direction2;
            if (std::abs(nb.kappa1 - nb.kappa2) > 1e-6 * scale) {  // not umbilic
              ASSERT_NEAR(std::abs(d.dot(ours)), 1, 1e-9) << name;
            }
          }
          ASSERT_LT((nb.direction2 - nb.normal.cross(nb.direction1)).norm(), 1e-14);
        }
      });
}

TEST(NeighborhoodTest, NormalDeviationIsHalfTheSecondFundamentalForm) {
  // formulas.md §1.7: n·(x(u0 + s u̇) − x(u0)) = ½ s² u̇Du̇ᵀ + O(s³); the seed omits the ½.
  const Torus<double> torus;
  auto g = test::rng(41);
  for (int i = 0; i < 200; ++i) {
    const double u = test::uniform(g, 0, 1), v = test::uniform(g, 0, 1);
    const double a = test::uniform(g, 0, 2 * kPi);
    const Vec2<double> udot(std::cos(a), std::sin(a));
    const auto nb = neighborhood(torus, u, v);
    auto deviation_over_s2 = [&](double s) {
      const Vec3<double> x = torus.position(u + s * udot(0), v + s * udot(1));
      return nb.normal.dot(x - nb.position) / (s * s);
    };
    // Richardson in s cancels the O(s) term of deviation/s².
    const double s = 1e-4, limit = 2 * deviation_over_s2(s / 2) - deviation_over_s2(s);
    const double form = (udot * nb.curvature * udot.transpose())(0);
    EXPECT_NEAR(limit, 0.5 * form, 1e-5 * std::abs(form) + 1e-6);
    if (std::abs(form) > 1) {
      EXPECT_GT(std::abs(limit - form), 0.25 * std::abs(form));  // and not the seed's 1×
    }
  }
}

TEST(NeighborhoodTest, NormalCurvatureFollowsEulersFormula) {
  // k_n along the direction at angle θ from d1 is κ1 cos²θ + κ2 sin²θ.
  const auto nb = neighborhood(BezierPatch<double>::example(), 0.3, 0.6);
  for (double theta = 0; theta < kPi; theta += 0.1) {
    const Vec3<double> d = std::cos(theta) * nb.direction1 + std::sin(theta) * nb.direction2;
    const double expected =
        nb.kappa1 * std::pow(std::cos(theta), 2) + nb.kappa2 * std::pow(std::sin(theta), 2);
    EXPECT_NEAR(normal_curvature(nb, parameter_direction(nb, d)), expected, 1e-12);
  }
}

TEST(NeighborhoodTest, ParameterDirectionInvertsTheTangents) {
  const auto nb = neighborhood(BezierPatch<double>::example(), 0.7, 0.2);
  const Vec2<double> udot(0.3, -1.1);
  const Vec3<double> d = udot * nb.tangents;
  EXPECT_LT((parameter_direction(nb, d) - udot).norm(), 1e-13);
}

// --------------------------------------------------------------- orientation

TEST(NeighborhoodTest, SwappingTheParametersFlipsTheNormalAndTheCurvatureSigns) {
  const Sphere<double> sphere{2};
  const auto swapped = make_surface([sphere](auto u, auto v) { return sphere.position(v, u); });
  const auto out = neighborhood(sphere, 0.3, 0.4);
  const auto in = neighborhood(swapped, 0.4, 0.3);
  EXPECT_LT((out.normal + in.normal).norm(), 1e-14);
  EXPECT_NEAR(in.kappa1, 0.5, 1e-13);  // inward normal: the sphere bends towards it
  EXPECT_NEAR(in.gaussian_curvature, out.gaussian_curvature, 1e-14);
  EXPECT_NEAR(in.mean_curvature, -out.mean_curvature, 1e-14);
}

TEST(NeighborhoodTest, FlipOrientationIsAnInvolutionAndKeepsTheFrameRightHanded) {
  const auto nb = neighborhood(Torus<double>{}, 0.1, 0.7);
  const auto f = flip_orientation(nb);
  EXPECT_TRUE(f.flipped);
  EXPECT_EQ(f.normal, -nb.normal);
  EXPECT_EQ(f.curvature, -nb.curvature);
  EXPECT_LT((f.direction1.cross(f.direction2) - f.normal).norm(), 1e-14);
  EXPECT_LT((nb.direction1.cross(nb.direction2) - nb.normal).norm(), 1e-14);
  const auto ff = flip_orientation(f);
  EXPECT_FALSE(ff.flipped);
  EXPECT_EQ(ff.normal, nb.normal);
  EXPECT_EQ(ff.kappa1, nb.kappa1);
  EXPECT_EQ(ff.direction1, nb.direction1);
}

TEST(NeighborhoodTest, HessianStoresTheThreeDistinctRows) {
  const Torus<double> torus;
  const auto d = torus.derivatives(0.2, 0.3);
  const auto nb = neighborhood(torus, 0.2, 0.3);
  EXPECT_EQ(nb.hessian[0], d.d2pdu2);
  EXPECT_EQ(nb.hessian[1], d.d2pdudv);
  EXPECT_EQ(nb.hessian[2], d.d2pdv2);
  EXPECT_EQ(nb.curvature(0, 1), nb.curvature(1, 0));  // D_vu = D_uv
  EXPECT_EQ(nb.uv, Vec2<double>(0.2, 0.3));
}

}  // namespace
}  // namespace dgtex
