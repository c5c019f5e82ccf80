// Footprint shapes (§1.10–1.16) against brute force: the parallelogram's corners are the images
// of the unit pixel's corners; the rectangle is their bounding box; the ellipse's diameters
// and axes are the extremes of |½[cos θ sin θ]·J|·2 over θ (sampled) and match Eigen's SVD.
#include "dgtex/footprint/footprint.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <limits>
#include <numbers>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

TextureJacobian<double> random_jacobian(std::mt19937_64& g) {
  TextureJacobian<double> j;
  std::normal_distribution<double> n;
  j.duv_dij << n(g), n(g), n(g), n(g);
  j.status = Status::ok;
  return j;
}

TEST(Footprint, ParallelogramAndRectangle) {
  auto g = test::rng(231);
  for (int k = 0; k < 1000; ++k) {
    const Footprint<double> f = make_footprint(random_jacobian(g));
    const auto q = f.parallelogram();
    const Vec2<double> corners[4] = {{0.5, 0.5}, {0.5, -0.5}, {-0.5, -0.5}, {-0.5, 0.5}};
    Vec2<double> lo(1e9, 1e9), hi(-1e9, -1e9);
    for (int c = 0; c < 4; ++c) {
      const Vec2<double> image = corners[c] * f.duv_dij;  // [di dj]·J
      EXPECT_LT((q.row(c) - image).norm(), 1e-15);
      lo = lo.cwiseMin(image), hi = hi.cwiseMax(image);
    }
    EXPECT_LT((f.rectangle() - (hi - lo)).norm(), 1e-14);  // §1.11 is the bounding box
  }
}

TEST(Footprint, EllipseMatchesBruteForceAndSVD) {
  auto g = test::rng(232);
  for (int k = 0; k < 1000; ++k) {
    const Footprint<double> f = make_footprint(random_jacobian(g));
    const Ellipse<double> e = f.ellipse();
    double best = 0, worst = 1e9;
    Vec2<double> best_dir(1, 0);
    for (int s = 0; s < 3600; ++s) {
      const double th = std::numbers::pi * s / 3600;
      const Vec2<double> image = Vec2<double>(std::cos(th), std::sin(th)) * f.duv_dij;
      if (image.norm() > best) best = image.norm(), best_dir = image.normalized();
      worst = std::min(worst, image.norm());
    }
    EXPECT_NEAR(e.major_diameter, best, 1e-6 * best);
    EXPECT_NEAR(e.minor_diameter, worst, 1e-3 * best);  // sampling is coarse near the minimum
    EXPECT_GT(std::abs(e.major_axis.dot(best_dir)), 1 - 1e-4);
    EXPECT_NEAR(e.major_axis.dot(e.minor_axis), 0, 1e-14);
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(f.duv_dij).singularValues();
    EXPECT_NEAR(e.major_diameter, sv(0), 1e-12 * sv(0));
    EXPECT_NEAR(f.circle_diameter(Norm::sigma1), sv(0), 1e-12 * sv(0));
    EXPECT_NEAR(f.circle_diameter(Norm::sqrt_area), std::sqrt(sv(0) * sv(1)), 1e-12 * sv(0));
  }
}

template <class S>
class FootprintScaleTest : public ::testing::Test {};
TYPED_TEST_SUITE(FootprintScaleTest, test::Scalars);

TYPED_TEST(FootprintScaleTest, EllipseKeepsHugeTinySingularAndZeroJacobians) {
  // The ellipse of s·J0 is s times J0's (Eigen's SVD in double) for s across S's whole range —
  // subnormal entries, entries whose squares overflow — and a rank-1 J has σ₂ = 0, J = 0 has
  // nothing but zeros: never Inf or NaN.
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-13, 2e-6);
  auto g = test::rng(233);
  const double lo = std::log2(double(std::numeric_limits<S>::denorm_min())) + 30;
  const double hi = std::log2(double(std::numeric_limits<S>::max())) - 4;
  for (int k = 0; k < 1000; ++k) {
    const TextureJacobian<double> j0 = random_jacobian(g);
    const int e = int(test::uniform(g, lo, hi));
    Footprint<S> f;
    f.duv_dij = j0.duv_dij.unaryExpr([e](double x) { return S(std::ldexp(x, e)); });
    f.status = Status::ok;
    const Eigen::Vector2d sv =
        Eigen::JacobiSVD<Eigen::Matrix2d>(f.duv_dij.template cast<double>()).singularValues();
    const Ellipse<S> el = f.ellipse();
    ASSERT_TRUE(std::isfinite(el.major_diameter) && std::isfinite(el.minor_diameter)) << e;
    ASSERT_NEAR(double(el.major_diameter) / sv(0), 1, tol) << "scale 2^" << e;
    ASSERT_NEAR(double(el.minor_diameter) / sv(0), sv(1) / sv(0), tol) << "scale 2^" << e;
    ASSERT_NEAR(double(el.major_axis.norm()), 1, tol);
  }
  Footprint<S> rank1;
  rank1.duv_dij << S(3), S(4), S(6), S(8);
  rank1.status = Status::ok;
  EXPECT_NEAR(double(rank1.ellipse().major_diameter), std::sqrt(125.0), 1e-5);
  EXPECT_EQ(rank1.ellipse().minor_diameter, S(0));
  Footprint<S> zero;
  zero.status = Status::ok;
  const Ellipse<S> z = zero.ellipse();
  EXPECT_EQ(z.major_diameter, S(0));
  EXPECT_EQ(z.minor_diameter, S(0));
  EXPECT_TRUE(z.major_axis.allFinite() && z.minor_axis.allFinite());
}

TEST(Footprint, NoDerivativesIsAnExplicitState) {
  const Footprint<double> none = make_footprint(TextureJacobian<double>{});
  EXPECT_FALSE(none.valid());
  EXPECT_EQ(none.status, Status::no_derivatives);
  TextureJacobian<double> edge;
  edge.status = Status::edge_on;
  edge.duv_dij.setConstant(5);  // ignored: an invalid Jacobian has no shape
  EXPECT_EQ(make_footprint(edge).status, Status::edge_on);
  EXPECT_EQ(make_footprint(edge).duv_dij, Mat2<double>::Zero());
}

TEST(Footprint, JacobianGivesBackWhatATextureLookupTakes) {
  auto g = test::rng(37);
  for (int i = 0; i < 100; ++i) {
    const TextureJacobian<double> j = random_jacobian(g);
    const TextureJacobian<double> back = make_footprint(j).jacobian();
    EXPECT_EQ(back.duv_dij, j.duv_dij);
    EXPECT_EQ(back.status, Status::ok);
  }
  TextureJacobian<double> edge;
  edge.status = Status::edge_on;
  const TextureJacobian<double> back = make_footprint(edge).jacobian();
  EXPECT_EQ(back.status, Status::edge_on);  // an invalid footprint stays invalid for the lookup
  EXPECT_EQ(back.duv_dij, Mat2<double>::Zero());
}

TEST(Footprint, SolidFootprintAxesMatchSVD) {
  auto g = test::rng(233);
  std::normal_distribution<double> n;
  for (int k = 0; k < 1000; ++k) {
    SolidTextureJacobian<double> j;
    for (int a = 0; a < 6; ++a)
      j.duvw_dij(a) = n(g);
    j.status = Status::ok;
    const SolidFootprint<double> f = make_solid_footprint(j);
    Eigen::JacobiSVD<Mat23<double>> svd(j.duvw_dij, Eigen::ComputeFullV);
    EXPECT_NEAR(f.major_diameter(), svd.singularValues()(0), 1e-12 * svd.singularValues()(0));
    EXPECT_NEAR(f.minor_diameter(), svd.singularValues()(1), 1e-12 * svd.singularValues()(0));
    const Vec3<double> v1 = svd.matrixV().col(0).transpose();
    if (svd.singularValues()(0) > 1.01 * svd.singularValues()(1)) {
      EXPECT_NEAR(std::abs(f.major_axis().dot(v1)), 1, 1e-8);
    }
    EXPECT_NEAR(f.sphere_diameter(Norm::heckbert),
                std::max(j.duvw_dij.row(0).norm(), j.duvw_dij.row(1).norm()), 1e-14);
  }
}

}  // namespace
}  // namespace dgtex
