// SimdScalar lane by lane against the plain scalar: arithmetic exactly, the elementary
// functions against std:: within a few ulp (the vectorised ones: Eigen's for float, libmvec's
// sin/cos for double), non-finite values as std:: gives them, and Eigen's vector algebra over
// lanes equal to the same algebra per lane.
#include "dgtex/math/simd_scalar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dgtex/math/conventions.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

template <class S_, int N_>
struct Lanes {
  using S = S_;
  static constexpr int N = N_;
};

template <class L>
class SimdScalarTest : public ::testing::Test {};
using LaneTypes = ::testing::Types<Lanes<float, 8>, Lanes<float, 16>, Lanes<double, 4>>;
TYPED_TEST_SUITE(SimdScalarTest, LaneTypes);

template <class S, int N, class Draw>
SimdScalar<S, N> draw(Draw&& d) {
  SimdScalar<S, N> x;
  for (int k = 0; k < N; ++k)
    x.set(k, S(d()));
  return x;
}

/// |a − b| ≤ ulps · ε · max(|b|, tiny), or both NaN, or the same infinity.
template <class S>
::testing::AssertionResult within_ulps(S a, S b, double ulps) {
  if (std::isnan(b))
    return std::isnan(a) ? ::testing::AssertionSuccess()
                         : ::testing::AssertionFailure() << a << " is not NaN";
  if (std::isinf(b))
    return a == b ? ::testing::AssertionSuccess()
                  : ::testing::AssertionFailure() << a << " vs " << b;
  const double scale = std::max(std::abs(double(b)), double(std::numeric_limits<S>::min()));
  const double err = std::abs(double(a) - double(b)) / (scale * std::numeric_limits<S>::epsilon());
  if (err <= ulps) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << ": " << err << " ulp";
}

TYPED_TEST(SimdScalarTest, ArithmeticIsThePlainArithmeticInEveryLane) {
  using S = typename TypeParam::S;
  constexpr int N = TypeParam::N;
  auto g = test::rng(91);
  const auto u = [&] { return test::uniform(g, -10, 10); };
  for (int i = 0; i < 1000; ++i) {
    const SimdScalar<S, N> a = draw<S, N>(u), b = draw<S, N>(u);
    SimdScalar<S, N> c = a;
    c += b;
    c *= a;
    c -= S(3);
    c /= b;
    const SimdScalar<S, N> e = -(a * b - a / b) + S(2) * a - 1;
    for (int k = 0; k < N; ++k) {
      ASSERT_EQ((a + b)[k], a[k] + b[k]);
      ASSERT_EQ((a - b)[k], a[k] - b[k]);
      ASSERT_EQ((a * b)[k], a[k] * b[k]);
      ASSERT_EQ((a / b)[k], a[k] / b[k]);
      S r = a[k];
      r += b[k], r *= a[k], r -= S(3), r /= b[k];
      ASSERT_EQ(c[k], r);
      ASSERT_EQ(e[k], -(a[k] * b[k] - a[k] / b[k]) + S(2) * a[k] - S(1));
    }
  }
  const SimdScalar<S, N> seven(7), half(0.5);
  for (int k = 0; k < N; ++k) {
    EXPECT_EQ(seven[k], S(7));
    EXPECT_EQ(half[k], S(0.5));
  }
}

TYPED_TEST(SimdScalarTest, FunctionsMatchStdInEveryLane) {
  using S = typename TypeParam::S;
  constexpr int N = TypeParam::N;
  auto g = test::rng(92);
  // Eigen's float functions are within 2–3 ulp of std's (its tan, a quotient of two, within
  // 4); libmvec's double sin/cos within 4; the others are std:: per lane or exact (sqrt).
  const double ulps = 4;
  for (int i = 0; i < 2000; ++i) {
    const SimdScalar<S, N> x = draw<S, N>([&] { return test::uniform(g, -20, 20); });
    const SimdScalar<S, N> unit = draw<S, N>([&] { return test::uniform(g, -1, 1); });
    const SimdScalar<S, N> pos = draw<S, N>([&] { return test::uniform(g, 1e-3, 50); });
    const SimdScalar<S, N> small = draw<S, N>([&] { return test::uniform(g, -5, 5); });
    SimdScalar<S, N> s, c;
    sincos(x, s, c);
    const SimdScalar<S, N> values[] = {
        sin(x),      cos(x),      tan(unit),  asin(unit), acos(unit), atan(x),       sinh(small),
        cosh(small), tanh(small), exp(small), log(pos),   sqrt(pos),  atan2(x, unit)};
    for (int k = 0; k < N; ++k) {
      SCOPED_TRACE(testing::Message() << "x " << x[k] << " unit " << unit[k] << " pos " << pos[k]
                                      << " small " << small[k]);
      // Near a zero of sin or cos the absolute error is what is bounded: ε, not ulps of a tiny
      // value.
      const S eps = std::numeric_limits<S>::epsilon();
      ASSERT_NEAR(s[k], std::sin(x[k]), ulps * eps);
      ASSERT_NEAR(c[k], std::cos(x[k]), ulps * eps);
      ASSERT_EQ(values[0][k], s[k]);
      ASSERT_EQ(values[1][k], c[k]);
      const S ref[] = {std::sin(x[k]),           std::cos(x[k]),      std::tan(unit[k]),
                       std::asin(unit[k]),       std::acos(unit[k]),  std::atan(x[k]),
                       std::sinh(small[k]),      std::cosh(small[k]), std::tanh(small[k]),
                       std::exp(small[k]),       std::log(pos[k]),    std::sqrt(pos[k]),
                       std::atan2(x[k], unit[k])};
      for (int f = 2; f < 13; ++f)
        ASSERT_TRUE(within_ulps(values[f][k], ref[f], ulps)) << "function " << f;
    }
  }
}

TYPED_TEST(SimdScalarTest, NonFiniteLanesStayInTheirLane) {
  using S = typename TypeParam::S;
  constexpr int N = TypeParam::N;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  SimdScalar<S, N> x(S(0.5));
  x.set(1, nan);
  x.set(2, inf);
  x.set(3, -inf);
  SimdScalar<S, N> s, c;
  sincos(x, s, c);
  const SimdScalar<S, N> r = sqrt(x), l = log(x), e = exp(x);
  for (int k = 0; k < N; ++k) {
    SCOPED_TRACE(k);
    EXPECT_TRUE(within_ulps(s[k], std::sin(x[k]), 4));  // sin(±inf) = NaN
    EXPECT_TRUE(within_ulps(c[k], std::cos(x[k]), 4));
    EXPECT_TRUE(within_ulps(r[k], std::sqrt(x[k]), 1));  // sqrt(−inf) = NaN
    EXPECT_TRUE(within_ulps(l[k], std::log(x[k]), 4));
    if (x[k] == -inf)  // Eigen's exp clamps its argument: the smallest normal, not 0
      EXPECT_LE(e[k], std::numeric_limits<S>::min());
    else
      EXPECT_TRUE(within_ulps(e[k], std::exp(x[k]), 4));
  }
  for (int k = 4; k < N; ++k)
    EXPECT_TRUE(std::isfinite(s[k]) && std::isfinite(r[k]) && std::isfinite(l[k]));
}

TYPED_TEST(SimdScalarTest, EigenAlgebraOverLanesIsTheAlgebraOfEachLane) {
  using S = typename TypeParam::S;
  using L = SimdScalar<S, TypeParam::N>;
  auto g = test::rng(93);
  const auto u = [&] { return test::uniform(g, -2, 2); };
  for (int i = 0; i < 200; ++i) {
    Vec3<L> a, b;
    for (int c = 0; c < 3; ++c)
      a(c) = draw<S, TypeParam::N>(u), b(c) = draw<S, TypeParam::N>(u);
    const Vec3<L> cross = a.cross(b);
    const L dot = a.dot(b), norm2 = a.squaredNorm();
    const Vec3<L> combo = L(2) * a - b * L(S(0.5));
    for (int k = 0; k < TypeParam::N; ++k) {
      const Vec3<S> ak(a(0)[k], a(1)[k], a(2)[k]), bk(b(0)[k], b(1)[k], b(2)[k]);
      const Vec3<S> ck = ak.cross(bk), mk = S(2) * ak - bk * S(0.5);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(cross(c)[k], ck(c));
        ASSERT_EQ(combo(c)[k], mk(c));
      }
      ASSERT_NEAR(dot[k], ak.dot(bk), 4 * std::numeric_limits<S>::epsilon() * 12);
      ASSERT_NEAR(norm2[k], ak.squaredNorm(), 4 * std::numeric_limits<S>::epsilon() * 12);
    }
  }
}

}  // namespace
}  // namespace dgtex
