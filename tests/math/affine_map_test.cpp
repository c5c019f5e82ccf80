// Affine maps (§9): they reproduce their correspondences, and §9.1's differenced Jacobian
// equals the full solve's linear part (an independent second computation).
#include "dgtex/math/affine_map.hpp"

#include <gtest/gtest.h>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

TEST(AffineMap, TwoDToNDFromThreePoints) {
  auto g = test::rng(251);
  for (int k = 0; k < 1000; ++k) {
    std::array<Vec2<double>, 3> ij;
    for (auto& p : ij)
      p = test::uniform_vector<2>(g, 0, 100);
    Eigen::Matrix<double, 3, 4> values;
    for (int a = 0; a < 12; ++a)
      values(a) = test::uniform(g, -5, 5);
    const auto t = affine_map_2d<double, 4>(ij, values);
    const auto j = affine_jacobian_2d<double, 4>(ij, values);
    ASSERT_TRUE(t && j);
    for (int m = 0; m < 3; ++m)
      ASSERT_LT((Vec3<double>(ij[m](0), ij[m](1), 1) * *t - values.row(m)).norm(), 1e-10);
    ASSERT_LT((*j - t->topRows<2>()).norm(), 1e-10 * j->norm());
  }
}

TEST(AffineMap, ThreeDToNDFromFourPoints) {
  auto g = test::rng(252);
  for (int k = 0; k < 1000; ++k) {
    std::array<Vec3<double>, 4> ijk;
    for (auto& p : ijk)
      p = test::uniform_vector<3>(g, -1, 1);
    Eigen::Matrix<double, 4, 2> values;
    for (int a = 0; a < 8; ++a)
      values(a) = test::uniform(g, -5, 5);
    const auto t = affine_map_3d<double, 2>(ijk, values);
    const auto j = affine_jacobian_3d<double, 2>(ijk, values);
    if (!t) continue;  // nearly coplanar draws
    ASSERT_TRUE(j.has_value());
    for (int m = 0; m < 4; ++m)
      ASSERT_LT((ijk[m].homogeneous() * *t - values.row(m)).norm(), 1e-8 * (1 + t->norm()));
    ASSERT_LT((*j - t->topRows<3>()).norm(), 1e-8 * j->norm());
  }
}

TEST(AffineMap, DegenerateCorrespondencesAreRefused) {
  const std::array<Vec2<double>, 3> line{Vec2<double>(0, 0), Vec2<double>(1, 1),
                                         Vec2<double>(2, 2)};
  const Eigen::Matrix<double, 3, 2> v = Eigen::Matrix<double, 3, 2>::Ones();
  EXPECT_FALSE((affine_map_2d<double, 2>(line, v)).has_value());
  EXPECT_FALSE((affine_jacobian_2d<double, 2>(line, v)).has_value());
}

}  // namespace
}  // namespace dgtex
