// Real roots of a polynomial in an interval (math/polynomial_roots.hpp): against quartics built
// from known roots (real, and a complex pair besides), against Eigen's companion-matrix solver
// on random coefficients, and at the edges — lower degrees, roots on the interval's ends, a
// double root, no roots. Float and double.
#include "dgtex/math/polynomial_roots.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/Polynomials>
#include <vector>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

template <class S>
class PolynomialRootsTest : public ::testing::Test {};
TYPED_TEST_SUITE(PolynomialRootsTest, test::Scalars);

/// The coefficients (increasing powers) of k·∏(t − r_i)·(t² + p t + q).
std::array<double, 5> from_roots(double k, double r0, double r1, double p, double q) {
  // (t − r0)(t − r1) = t² − (r0 + r1) t + r0 r1
  const double b = -(r0 + r1), c = r0 * r1;
  return {k * c * q, k * (b * q + c * p), k * (q + b * p + c), k * (p + b), k};
}

template <class S, std::size_t M>
std::array<S, M> cast(const std::array<double, M>& c) {
  std::array<S, M> out;
  for (std::size_t k = 0; k < M; ++k)
    out[k] = S(c[k]);
  return out;
}

TYPED_TEST(PolynomialRootsTest, QuarticsFromKnownRoots) {
  using S = TypeParam;
  // (Roots 0.05 apart are ill-conditioned in float coefficients: a few 1e-3 of movement.)
  const double tol = std::is_same_v<S, float> ? 1e-2 : 1e-9;
  auto g = test::rng(41);
  for (int trial = 0; trial < 20000; ++trial) {
    // Four separated real roots, or two and a complex pair (t² + p t + q, p² < 4q).
    std::vector<double> real;
    double r[4];
    for (double& x : r)
      x = test::uniform(g, -2, 2);
    std::sort(r, r + 4);
    if (r[1] - r[0] < 0.05 || r[2] - r[1] < 0.05 || r[3] - r[2] < 0.05) continue;
    const bool pair = trial % 2 == 1;
    const double k = test::uniform(g, 0.1, 10) * (trial % 3 == 0 ? -1 : 1);
    std::array<double, 5> c;
    if (pair) {
      const double re = test::uniform(g, -2, 2), im = test::uniform(g, 0.05, 2);
      c = from_roots(k, r[0], r[3], -2 * re, re * re + im * im);
      real = {r[0], r[3]};
    } else {
      c = from_roots(k, r[0], r[1], -(r[2] + r[3]), r[2] * r[3]);
      real = {r[0], r[1], r[2], r[3]};
    }
    const double lo = test::uniform(g, -2.5, 0), hi = test::uniform(g, 0, 2.5);
    std::vector<double> expected;
    for (const double x : real)
      if (x > lo + 1e-6 && x < hi - 1e-6) expected.push_back(x);
    if (std::any_of(real.begin(), real.end(),
                    [&](double x) { return std::abs(x - lo) <= 1e-6 || std::abs(x - hi) <= 1e-6; }))
      continue;  // a root on an end: the float coefficients may put it either side
    S roots[4];
    const int n = polynomial_roots_in(cast<S>(c), S(lo), S(hi), roots);
    ASSERT_EQ(n, int(expected.size())) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(double(roots[i]), expected[std::size_t(i)], tol) << "trial " << trial;
  }
}

TEST(PolynomialRoots, AgreeWithEigensCompanionMatrixSolver) {
  auto g = test::rng(42);
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<double, 5> c;
    Eigen::Matrix<double, 5, 1> e;
    for (int k = 0; k < 5; ++k)
      e(k) = c[std::size_t(k)] = test::uniform(g, -1, 1);
    Eigen::PolynomialSolver<double, 4> solver(e);
    std::vector<double> real;
    bool near_double = false;
    for (const auto& z : solver.roots()) {
      if (std::abs(z.imag()) < 1e-7)
        real.push_back(z.real());
      else if (std::abs(z.imag()) < 1e-3)
        near_double = true;
    }
    std::sort(real.begin(), real.end());
    for (std::size_t i = 1; i < real.size(); ++i)
      near_double |= real[i] - real[i - 1] < 1e-3;
    if (near_double) continue;  // a near-double root: either answer is right
    const double lo = -3, hi = 3;
    std::vector<double> expected;
    for (const double x : real)
      if (x > lo && x < hi) expected.push_back(x);
    double roots[4];
    const int n = polynomial_roots_in(c, lo, hi, roots);
    ASSERT_EQ(n, int(expected.size())) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(roots[i], expected[std::size_t(i)], 1e-8 * (1 + std::abs(roots[i])));
    ++compared;
  }
  EXPECT_GT(compared, 15000);
}

TYPED_TEST(PolynomialRootsTest, EdgesLowerDegreesAndDoubleRoots) {
  using S = TypeParam;
  S r[4];
  // (t − 1)² touches zero at t = 1 exactly: one root, found at the derivative's root.
  ASSERT_EQ(polynomial_roots_in(std::array<S, 3>{1, -2, 1}, S(-5), S(5), r), 1);
  EXPECT_EQ(r[0], S(1));
  // No real roots: t² + 1.
  EXPECT_EQ(polynomial_roots_in(std::array<S, 3>{1, 0, 1}, S(-5), S(5), r), 0);
  // A root on each end of the interval counts once.
  ASSERT_EQ(polynomial_roots_in(std::array<S, 3>{-1, 0, 1}, S(-1), S(1), r), 2);
  EXPECT_EQ(r[0], S(-1));
  EXPECT_EQ(r[1], S(1));
  // A zero leading coefficient is the lower degree: 2t − 1 written as a quartic.
  ASSERT_EQ(polynomial_roots_in(std::array<S, 5>{-1, 2, 0, 0, 0}, S(0), S(1), r), 1);
  EXPECT_NEAR(double(r[0]), 0.5, 1e-6);
  // The zero polynomial reports none (every t is a root), whatever its length.
  EXPECT_EQ(polynomial_roots_in(std::array<S, 5>{0, 0, 0, 0, 0}, S(-1), S(1), r), 0);
  // Constants have no roots; an empty or reversed interval has none.
  EXPECT_EQ(polynomial_roots_in(std::array<S, 2>{3, 0}, S(-1), S(1), r), 0);
  EXPECT_EQ(polynomial_roots_in(std::array<S, 3>{-1, 0, 1}, S(2), S(-2), r), 0);
  // The cubic t³ − t: −1, 0, 1 in increasing order.
  ASSERT_EQ(polynomial_roots_in(std::array<S, 4>{0, -1, 0, 1}, S(-2), S(2), r), 3);
  EXPECT_NEAR(double(r[0]), -1, 1e-6);
  EXPECT_NEAR(double(r[1]), 0, 1e-6);
  EXPECT_NEAR(double(r[2]), 1, 1e-6);
}

}  // namespace
}  // namespace dgtex
