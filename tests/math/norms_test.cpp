// Matrix norms (§1.12, §13): the induced-norm definitions against brute force over the unit
// balls, σ₁ and σ₂ against Eigen's SVD, and the inequalities of formulas.md §13 over 10⁵
// seeded random Jacobians (Gaussian entries, and R(α)·diag(s₁, s₂)·R(β) with anisotropy up
// to 55:1). The seed's printed "L2" is pinned as wrong.
#include "dgtex/math/norms.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <numbers>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;

Mat2<double> rotation(double a) {
  Mat2<double> r;
  r << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  return r;
}

/// The k-th of 10⁵ random Jacobians: even k Gaussian entries, odd k a rotated anisotropic
/// ellipse with axis ratio up to 55.
Mat2<double> random_jacobian(std::mt19937_64& g, int k) {
  if (k % 2 == 0) {
    std::normal_distribution<double> n;
    Mat2<double> j;
    j << n(g), n(g), n(g), n(g);
    return j;
  }
  const double s1 = test::uniform(g, 0.1, 10), ratio = test::uniform(g, 1, 55);
  const double before = test::uniform(g, 0, 2 * kPi), after = test::uniform(g, 0, 2 * kPi);
  return rotation(before) * Mat2<double>(Eigen::Vector2d(s1, s1 / ratio).asDiagonal()) *
         rotation(after);
}

TEST(Norms, InducedNormDefinitionsMatchBruteForce) {
  // ‖J‖_p = max ‖x J‖_p / ‖x‖_p over row vectors x, sampled densely on each unit sphere
  // (vertices of the L1 and L∞ balls included, where those maxima are attained).
  auto g = test::rng(71);
  for (int t = 0; t < 200; ++t) {
    const Mat2<double> j = random_jacobian(g, t);
    double l1 = 0, linf = 0, l2 = 0;
    const int n = 4000;
    for (int k = 0; k <= n; ++k) {
      const double s = -1 + 2.0 * k / n;  // parameter along the ball's boundary, ends included
      const Vec2<double> x1(s, 1 - std::abs(s)), x1m(s, std::abs(s) - 1);  // |x|₁ = 1
      const Vec2<double> xi(s, 1), xj(1, s);                               // |x|∞ = 1
      const Vec2<double> x2(std::cos(kPi * s), std::sin(kPi * s));         // |x|₂ = 1
      l1 = std::max({l1, (x1 * j).lpNorm<1>(), (x1m * j).lpNorm<1>()});
      linf =
          std::max({linf, (xi * j).lpNorm<Eigen::Infinity>(), (xj * j).lpNorm<Eigen::Infinity>()});
      l2 = std::max(l2, (x2 * j).norm());
    }
    EXPECT_NEAR(norm_l1(j), l1, 1e-12 * l1);
    EXPECT_NEAR(norm_linf(j), linf, 1e-12 * linf);
    EXPECT_NEAR(sigma1(j), l2, 1e-6 * l2);  // angular sampling error ≤ σ₁(1 − cos(π/n))
    EXPECT_GE(sigma1(j), l2 * (1 - 1e-15));
  }
}

TEST(Norms, SingularValuesMatchEigensSVD) {
  auto g = test::rng(72);
  for (int k = 0; k < 100000; ++k) {
    const Mat2<double> j = random_jacobian(g, k);
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(j).singularValues();
    const auto s = singular_values(j);
    ASSERT_NEAR(s.sigma1, sv(0), 1e-13 * sv(0));
    ASSERT_NEAR(s.sigma2, sv(1), 1e-12 * sv(0));
    ASSERT_NEAR(sqrt_area_scale(j), std::sqrt(sv(0) * sv(1)), 1e-12 * sv(0));
    // float: the same closed form, within float rounding.
    const auto sf = singular_values(Mat2<float>(j.cast<float>()));
    ASSERT_NEAR(sf.sigma1, sv(0), 1e-6 * sv(0));
    ASSERT_NEAR(sf.sigma2, sv(1), 2e-6 * sv(0));
  }
}

TEST(Norms, TwoByThreeNormsMatchSVDAndDefinitions) {
  auto g = test::rng(73);
  std::normal_distribution<double> n;
  for (int k = 0; k < 100000; ++k) {
    Mat23<double> j;
    for (int a = 0; a < 6; ++a)
      j(a) = n(g);
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Mat23<double>>(j).singularValues();
    const auto s = singular_values(j);
    ASSERT_NEAR(s.sigma1, sv(0), 1e-12 * sv(0));
    ASSERT_NEAR(s.sigma2, sv(1), 1e-12 * sv(0));
    ASSERT_DOUBLE_EQ(norm_l1(j), std::max(j.row(0).lpNorm<1>(), j.row(1).lpNorm<1>()));
    ASSERT_DOUBLE_EQ(norm_heckbert(j), std::max(j.row(0).norm(), j.row(1).norm()));
    ASSERT_LE(norm_heckbert(j), s.sigma1 * (1 + 1e-14));  // §1.16
  }
}

TEST(Norms, InequalitiesOfSection13HoldOverRandomJacobians) {
  auto g = test::rng(74);
  int l1_below = 0, linf_below = 0, linf_below_heckbert = 0;
  const int n = 100000;
  const double eps = 1e-12;
  for (int k = 0; k < n; ++k) {
    const Mat2<double> j = random_jacobian(g, k);
    const double l1 = norm_l1(j), linf = norm_linf(j), heck = norm_heckbert(j);
    const auto [s1, s2] = singular_values(j);
    ASSERT_GE(std::max(l1, linf), s1 * (1 - eps));  // σ₁² ≤ L1·L∞
    ASSERT_LE(heck, s1 * (1 + eps));                // Heckbert never circumscribes
    ASSERT_GE(heck, s1 / std::sqrt(2) * (1 - eps));
    ASSERT_LE(heck, l1 * (1 + eps));
    ASSERT_GE(l1, s1 / std::sqrt(2) * (1 - eps));
    ASSERT_LE(l1, s1 * std::sqrt(2) * (1 + eps));
    ASSERT_GE(linf, s1 / std::sqrt(2) * (1 - eps));
    ASSERT_LE(linf, s1 * std::sqrt(2) * (1 + eps));
    ASSERT_LE(s2, sqrt_area_scale(j) * (1 + eps));
    ASSERT_LE(sqrt_area_scale(j), s1 * (1 + eps));
    l1_below += l1 < s1;
    linf_below += linf < s1;
    linf_below_heckbert += linf < heck;
  }
  // The seed's claims that L1 and L∞ each always circumscribe, and that L∞ ≥ Heckbert, are
  // false (formulas.md measures 13.8%, 13.9% and 10.6% on its own sample).
  EXPECT_GT(l1_below, n / 20);
  EXPECT_GT(linf_below, n / 20);
  EXPECT_GT(linf_below_heckbert, n / 50);
}

TEST(Norms, RotationInvariance) {
  // σ₁ is invariant under texture-space (J·R) and screen-space (R·J) rotation; Heckbert only
  // under texture-space rotation (formulas.md §13: "half true").
  Mat2<double> j = Mat2<double>(Eigen::Vector2d(4, 1).asDiagonal());
  double heck_min = 1e9, heck_max = 0;
  for (double a = 0; a < kPi; a += kPi / 90) {
    EXPECT_NEAR(sigma1(Mat2<double>(j * rotation(a))), 4, 1e-13);
    EXPECT_NEAR(sigma1(Mat2<double>(rotation(a) * j)), 4, 1e-13);
    EXPECT_NEAR(norm_heckbert(Mat2<double>(j * rotation(a))), 4, 1e-13);
    const double h = norm_heckbert(Mat2<double>(rotation(a) * j));
    heck_min = std::min(heck_min, h), heck_max = std::max(heck_max, h);
  }
  EXPECT_GT(heck_max / heck_min, 1.3);  // formulas.md: ×1.372 for a 4:1 ellipse
}

TEST(Norms, RowConventionL1IsTheMaximumRowSum) {
  Mat2<double> j;
  j << 1, 2, -3, 0.5;  // rows sum to 3 and 3.5; columns to 4 and 2.5
  EXPECT_DOUBLE_EQ(norm_l1(j), 3.5);
  EXPECT_DOUBLE_EQ(norm_linf(j), 4);
  EXPECT_DOUBLE_EQ(norm_heckbert(j), std::hypot(3, 0.5));
  EXPECT_DOUBLE_EQ(norm(j, Norm::l1), 3.5);
  EXPECT_DOUBLE_EQ(norm(j, Norm::sqrt_area), std::sqrt(6.5));
}

TEST(Norms, SeedPrintedL2IsWrong) {
  // For J = diag(4, 1) the printed formula gives √4 = 2; the spectral norm is 4.
  Mat2<double> j = Mat2<double>(Eigen::Vector2d(4, 1).asDiagonal());
  ASSERT_TRUE(seed_printed_l2_incorrect(j).has_value());
  EXPECT_DOUBLE_EQ(*seed_printed_l2_incorrect(j), 2);
  EXPECT_DOUBLE_EQ(sigma1(j), 4);
  // And it is complex (no value) wherever J has complex eigenvalues: for Gaussian entries
  // that happens with probability 1 − 1/√2 ≈ 29.3% (Edelman 1997; formulas.md's 39.5% is for
  // its own sample distribution).
  auto g = test::rng(75);
  std::normal_distribution<double> n;
  int complex = 0;
  for (int k = 0; k < 100000; ++k) {
    Mat2<double> m;
    m << n(g), n(g), n(g), n(g);
    complex += !seed_printed_l2_incorrect(m).has_value();
  }
  EXPECT_NEAR(complex / 1e5, 1 - 1 / std::sqrt(2.0), 0.005);
}

TEST(Norms, NamesRoundTrip) {
  for (Norm n : {Norm::l1, Norm::linf, Norm::heckbert, Norm::sigma1, Norm::sqrt_area})
    EXPECT_EQ(parse_norm(to_string(n)), n);
  EXPECT_FALSE(parse_norm("L2").has_value());
}

TEST(Norms, HugeAndTinyJacobiansKeepTheirNorms) {
  // Entries whose squares overflow or underflow float (and double): every norm of t·J is t
  // times the norm of J, for t = 2⁻¹⁰⁰ … 2¹⁰⁰ (float) and 2⁻⁹⁰⁰ … 2⁹⁰⁰ (double).
  Mat2<float> jf;
  jf << 3, -1, 0.5f, 2;
  Mat23<double> jd;
  jd << 3, -1, 0.5, 2, 1, -4;
  for (Norm n : {Norm::l1, Norm::linf, Norm::heckbert, Norm::sigma1, Norm::sqrt_area}) {
    const float base_f = norm(jf, n);
    for (int e : {-100, -70, 70, 100}) {
      const float t = std::ldexp(1.0f, e);
      EXPECT_FLOAT_EQ(norm(Mat2<float>(jf * t), n), base_f * t) << to_string(n) << " 2^" << e;
    }
    // Subnormal entries (2⁻¹⁴⁰): finite, and right to the subnormals' own precision.
    const float tiny = std::ldexp(1.0f, -140);
    EXPECT_NEAR(norm(Mat2<float>(jf * tiny), n) / tiny, base_f, 1e-3f * base_f) << to_string(n);
    const double base_d = norm(jd, n);
    for (int e : {-900, -600, 600, 900}) {
      const double t = std::ldexp(1.0, e);
      EXPECT_DOUBLE_EQ(norm(Mat23<double>(jd * t), n), base_d * t) << to_string(n) << " 2^" << e;
    }
  }
}

TEST(Norms, AThinHugeEllipseKeepsItsMinorAxis) {
  // σ₂ of a thin ellipse comes from |det|/σ₁, whose products overflowed float for entries
  // ~10²⁰ (σ₂ = ∞ then) and underflowed for entries ~10⁻²⁰ (σ₂ = 0).
  for (int e : {-70, 0, 70}) {
    const float t = std::ldexp(1.0f, e);
    Mat2<float> j;
    j << t, 0, 0, 1e-3f * t;
    const SingularValues<float> sv = singular_values(Mat2<float>(j * rotation(0.3).cast<float>()));
    EXPECT_FLOAT_EQ(sv.sigma1, t) << e;
    EXPECT_NEAR(sv.sigma2 / t, 1e-3f, 1e-6f) << e;
  }
}

TEST(Norms, DegenerateJacobians) {
  const Mat2<double> zero = Mat2<double>::Zero();
  EXPECT_EQ(sigma1(zero), 0);
  EXPECT_EQ(sigma2(zero), 0);
  Mat2<double> rank1;
  rank1 << 1, 2, 2, 4;
  EXPECT_NEAR(sigma1(rank1), 5, 1e-14);
  EXPECT_EQ(sigma2(rank1), 0);
}

}  // namespace
}  // namespace dgtex
