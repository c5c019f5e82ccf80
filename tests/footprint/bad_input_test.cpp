// Bad input for Jacobians: points behind the eye, w = 0, edge-on surfaces, degenerate
// correspondences and NaN — each a documented status, never NaN in a "valid" result.
#include <gtest/gtest.h>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/footprint/texture_jacobian.hpp"
#include "footprint/ray_cast.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

Camera<double> front_camera() {
  const auto v =
      look_at_view<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0), Vec3<double>(0, 1, 0));
  return make_camera<double>(Mat4<double>::Identity(), *v,
                             perspective_projection<double>(1, 1, 0.1, 100),
                             screen_map<double>(100, 100), 100, 100);
}

const Mat23<double> kFacing = (Mat23<double>() << 1, 0, 0, 0, 1, 0).finished();  // plane z = c

TEST(JacobianBadInput, BehindTheEyeAndAtInfinity) {
  const Camera<double> cam = front_camera();
  const Mat4<double>& a = cam.screen_from_world;
  EXPECT_EQ(jacobian_by_tangents(a, Vec3<double>(0, 0, -10), kFacing).status, Status::behind_eye);
  EXPECT_EQ(jacobian_by_tangents(a, Vec3<double>(1, 1, -5), kFacing).status, Status::at_infinity);
  EXPECT_EQ(jacobian_by_slide(cam, Vec3<double>(0, 0, -10), Vec3<double>(0, 0, -1), kFacing).status,
            Status::behind_eye);
  EXPECT_TRUE(jacobian_by_tangents(a, Vec3<double>(0, 0, 0), kFacing).valid());
}

TEST(JacobianBadInput, EdgeOnSurfaces) {
  // The plane x = 0.0 seen edge-on from the eye at (0, 0, −5): its tangents are y and z.
  const Camera<double> cam = front_camera();
  const Mat23<double> edge = (Mat23<double>() << 0, 1, 0, 0, 0, 1).finished();
  const auto j71 = jacobian_by_tangents(cam.screen_from_world, Vec3<double>(0, 0.3, 1), edge);
  EXPECT_EQ(j71.status, Status::edge_on);
  EXPECT_EQ(j71.duv_dij, Mat2<double>::Zero());
  const auto j8 = jacobian_by_slide(cam, Vec3<double>(0, 0.3, 1), Vec3<double>(1, 0, 0), edge);
  EXPECT_EQ(j8.status, Status::edge_on);
  bool ok = true;
  slide_onto_surface(Mat23<double>(Mat23<double>::Ones()), Vec3<double>(0, 0, 1),
                     Vec3<double>(1, 0, 0), &ok);
  EXPECT_FALSE(ok);
}

TEST(JacobianBadInput, TheHitStageSaysWhy) {
  // jacobian_at_hit() and its map and solid forms: the ray's own status, edge_on for a grazing
  // ray, non_finite_input for a NaN hit or gradient, degenerate_tangents — and zeros, never NaN.
  const Camera<double> cam = front_camera();
  const RayDifferentials<double> rd = camera_ray_differentials(cam, Vec2<double>(50.5, 50.5));
  ASSERT_TRUE(rd.valid());
  const Vec3<double> x = rd.origin + 5 * rd.direction, facing(0, 0, -1);
  const Mat32<double> grad = kFacing.transpose();
  const Mat3<double> grad3 = Mat3<double>::Identity();
  ASSERT_TRUE(jacobian_at_hit(rd, x, facing, kFacing).valid());
  ASSERT_TRUE(jacobian_at_hit_by_map(rd, x, facing, grad).valid());
  ASSERT_TRUE(solid_jacobian_at_hit(rd, x, facing, grad3).valid());
  RayDifferentials<double> none = rd;
  none.status = Status::no_derivatives;
  EXPECT_EQ(jacobian_at_hit(none, x, facing, kFacing).status, Status::no_derivatives);
  EXPECT_EQ(jacobian_at_hit_by_map(none, x, facing, grad).status, Status::no_derivatives);
  EXPECT_EQ(solid_jacobian_at_hit(none, x, facing, grad3).status, Status::no_derivatives);
  const Vec3<double> grazing = rd.direction.unitOrthogonal();
  const auto edge = jacobian_at_hit(rd, x, grazing, kFacing);
  EXPECT_EQ(edge.status, Status::edge_on);
  EXPECT_EQ(edge.duv_dij, Mat2<double>::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(jacobian_at_hit(rd, Vec3<double>(nan, 0, 0), facing, kFacing).status,
            Status::non_finite_input);
  Mat32<double> bad_grad = grad;
  bad_grad(2, 1) = nan;
  const auto jm = jacobian_at_hit_by_map(rd, x, facing, bad_grad);
  EXPECT_EQ(jm.status, Status::non_finite_input);
  EXPECT_TRUE(jm.duv_dij.allFinite());
  const Mat23<double> collapsed = (Mat23<double>() << 1, 0, 0, 2, 0, 0).finished();
  EXPECT_EQ(jacobian_at_hit(rd, x, facing, collapsed).status, Status::degenerate_tangents);
}

TEST(JacobianBadInput, DegenerateTangentsAndNaN) {
  const Camera<double> cam = front_camera();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Mat23<double> t = kFacing;
  t(0, 1) = nan;
  EXPECT_EQ(jacobian_by_tangents(cam.screen_from_world, Vec3<double>(0, 0, 0), t).status,
            Status::non_finite_input);
  EXPECT_EQ(jacobian_by_tangents(cam.screen_from_world, Vec3<double>(nan, 0, 0), kFacing).status,
            Status::non_finite_input);
  const Mat23<double> collapsed = (Mat23<double>() << 1, 0, 0, 2, 0, 0).finished();
  EXPECT_EQ(jacobian_from_surface_differentials(kFacing, collapsed).status,
            Status::degenerate_tangents);
  EXPECT_EQ(
      jacobian_from_projective_map(Mat3<double>(Mat3<double>::Zero()), Vec2<double>(1, 2)).status,
      Status::at_infinity);
}

TEST(JacobianBadInput, DegenerateCorrespondences) {
  // Collinear screen points, and w = 0.
  std::array<Correspondence<double>, 3> line{{{Vec2<double>(0, 0), Vec2<double>(0, 0), 1},
                                              {Vec2<double>(1, 1), Vec2<double>(1, 0), 1},
                                              {Vec2<double>(2, 2), Vec2<double>(0, 1), 1}}};
  EXPECT_FALSE(projective_map_from_correspondences(line).has_value());
  auto zero_w = line;
  zero_w[2] = {Vec2<double>(0, 2), Vec2<double>(0, 1), 0};
  EXPECT_FALSE(projective_map_from_correspondences(zero_w).has_value());
  // Fewer than three points: no derivatives, not zeros.
  const auto js = jacobians_from_correspondences(
      std::vector<Correspondence<double>>(line.begin(), line.begin() + 2));
  ASSERT_EQ(js.size(), 2u);
  EXPECT_EQ(js[0].status, Status::no_derivatives);
  // Three collinear: singular.
  const auto jl =
      jacobians_from_correspondences(std::vector<Correspondence<double>>(line.begin(), line.end()));
  EXPECT_EQ(jl[1].status, Status::singular);
}

TEST(JacobianBadInput, DefaultJacobianHasNoDerivatives) {
  const TextureJacobian<float> j;
  EXPECT_FALSE(j.valid());
  EXPECT_EQ(j.status, Status::no_derivatives);
}

TEST(FootprintBadInput, AValidFootprintHasFiniteSizesEverywhere) {
  // A J marked ok but holding NaN, or so large that its sums overflow, is not a valid
  // footprint; up to that, every size derived from a valid one is finite.
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               big = std::numeric_limits<double>::max();
  TextureJacobian<double> j;
  j.status = Status::ok;
  j.duv_dij << nan, 0, 0, 1;
  EXPECT_EQ(make_footprint(j).status, Status::non_finite_input);
  // Wherever the NaN is (maxCoeff() passes over a NaN after the first entry; the API fuzzer
  // found a valid footprint holding one).
  for (int k = 1; k < 4; ++k) {
    j.duv_dij << 1, 2, 3, 4;
    j.duv_dij(k / 2, k % 2) = nan;
    EXPECT_EQ(make_footprint(j).status, Status::non_finite_input) << k;
  }
  j.duv_dij << 1.7e308, 1.7e308, 0, 0;  // the L1 row sum overflows
  EXPECT_EQ(make_footprint(j).status, Status::non_finite_result);
  auto g = test::rng(31);
  for (int k = 0; k < 2000; ++k) {
    const double scale = std::ldexp(1.0, int(test::uniform(g, -1000, 1024)));
    j.duv_dij << test::uniform(g, -1, 1), test::uniform(g, -1, 1), test::uniform(g, -1, 1),
        test::uniform(g, -1, 1);
    j.duv_dij *= std::min(scale, big);
    const Footprint<double> f = make_footprint(j);
    if (!f.valid()) {
      EXPECT_EQ(f.status, Status::non_finite_result);
      EXPECT_TRUE(f.duv_dij.isZero());
      continue;
    }
    const Ellipse<double> e = f.ellipse();
    ASSERT_TRUE(f.parallelogram().allFinite() && f.rectangle().allFinite()) << k;
    ASSERT_TRUE(std::isfinite(e.major_diameter) && std::isfinite(e.minor_diameter)) << k;
    for (const Norm n : {Norm::l1, Norm::linf, Norm::heckbert, Norm::sigma1, Norm::sqrt_area})
      ASSERT_TRUE(std::isfinite(f.circle_diameter(n))) << k << " " << to_string(n);
  }
}

TEST(FootprintBadInput, SlidingNonFiniteDifferentialsIsNotUsable) {
  const double inf = std::numeric_limits<double>::infinity();
  Mat23<double> x;
  x << inf, 0, 0, 0, 1, 0;
  bool ok = true;
  const Mat23<double> xh =
      slide_onto_surface(x, Vec3<double>(0, 0, 1), Vec3<double>(0, 0, -1), &ok);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(xh.isZero());
  x(0, 0) = 1;
  EXPECT_TRUE(
      slide_onto_surface(x, Vec3<double>(0, 0, 1), Vec3<double>(0, 0, -1), &ok).allFinite());
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace dgtex
