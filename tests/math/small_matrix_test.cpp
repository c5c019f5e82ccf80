// The closed-form 2×2 adjugate and inverse against Eigen's inverse.
#include "dgtex/math/small_matrix.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

TEST(SmallMatrix, InverseMatchesEigen) {
  auto g = test::rng(61);
  for (int i = 0; i < 10000; ++i) {
    Mat2<double> m;
    m << test::uniform(g, -3, 3), test::uniform(g, -3, 3), test::uniform(g, -3, 3),
        test::uniform(g, -3, 3);
    const auto inv = inverse(m);
    ASSERT_TRUE(inv.has_value());
    const Mat2<double> ref = m.inverse();
    ASSERT_LE((*inv - ref).norm() / ref.norm(), 1e-13);
    ASSERT_LE((m * adjugate(m) - m.determinant() * Mat2<double>::Identity()).norm(),
              1e-13 * m.squaredNorm());
  }
}

TEST(SmallMatrix, SingularAndNonFiniteMatricesHaveNoInverse) {
  Mat2<double> rank1;
  rank1 << 1, 2, 2, 4;
  EXPECT_FALSE(inverse(rank1).has_value());
  EXPECT_FALSE(inverse(Mat2<double>(Mat2<double>::Zero())).has_value());
  Mat2<double> almost;
  almost << 1, 1, 1, 1 + 1e-17;  // rounds to exactly rank 1
  EXPECT_FALSE(inverse(almost).has_value());
  Mat2<double> nan = Mat2<double>::Identity();
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(inverse(nan).has_value());
  Mat2<float> tiny = Mat2<float>::Identity() * 1e-30f;  // det underflows to 0 in float
  EXPECT_FALSE(inverse(tiny).has_value());
  Mat2<double> small = Mat2<double>::Identity() * 1e-100;  // legitimately invertible
  ASSERT_TRUE(inverse(small).has_value());
  EXPECT_NEAR((*inverse(small))(0, 0), 1e100, 1e86);
}

}  // namespace
}  // namespace dgtex
