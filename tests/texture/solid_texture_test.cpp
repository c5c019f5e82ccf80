// Solid textures (§1.13–1.16): the parametrization's lookup inverts its map; the closed-form box
// average of the solid checker against dense midpoint integration; and, on a sphere seen by a
// camera, the checker filtered over the §8 solid footprint against the pixel integral by 16×16
// supersampled ray casts — far closer than point sampling where the cells are small.
#include "dgtex/texture/solid_texture.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"

#include <gtest/gtest.h>

#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

TEST(SolidTexture, ParametrizationLookupInvertsTheMap) {
  auto g = test::rng(601);
  SolidParametrization<double> sp;
  for (int k = 0; k < 12; ++k)
    sp.p(k) = test::uniform(g, -2, 2);
  sp.p.topRows<3>() += 3 * Mat3<double>::Identity();  // well conditioned
  for (int k = 0; k < 1000; ++k) {
    const Vec3<double> uvw = test::uniform_vector<3>(g, -5, 5);
    ASSERT_LT((sp.uvw(sp.position(uvw)) - uvw).norm(), 1e-12);
  }
}

TEST(SolidTexture, CheckerBoxAverageMatchesDenseIntegration) {
  auto g = test::rng(602);
  for (int k = 0; k < 40; ++k) {
    const Vec3<double> c = test::uniform_vector<3>(g, -4, 4);
    const Vec3<double> h = test::uniform_vector<3>(g, 0.05, 3);
    const int n = 80;
    double sum = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int d = 0; d < n; ++d)
          sum += solid_checker(Vec3<double>(c(0) - h(0) + 2 * h(0) * (a + 0.5) / n,
                                            c(1) - h(1) + 2 * h(1) * (b + 0.5) / n,
                                            c(2) - h(2) + 2 * h(2) * (d + 0.5) / n));
    // The midpoint rule on a discontinuous function: error ≲ (cells crossed)/n per axis.
    EXPECT_NEAR(solid_checker_box(c, h), sum / (n * n * n), 0.02);
  }
  EXPECT_EQ(solid_checker_box(Vec3<double>(0.5, 0.5, 1.5), Vec3<double>(0, 0, 0)), 1);
  EXPECT_NEAR(solid_checker_box(Vec3<double>(0, 0, 0), Vec3<double>(50, 50, 50)), 0.5, 1e-12);
}

TEST(SolidTexture, FilteredCheckerApproachesThePixelIntegral) {
  // A sphere textured by a solid checker with cells of 0.03 (≈ 1–4 pixels), seen at 256².
  SolidParametrization<double> sp;
  sp.p.topRows<3>() = 0.03 * Mat3<double>::Identity();
  const auto view =
      look_at_view<double>(Vec3<double>(3, -2, 1.5), Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
  const Camera<double> cam = make_camera<double>(Mat4<double>::Identity(), *view,
                                                 perspective_projection<double>(0.7, 1, 0.1, 100),
                                                 screen_map<double>(256, 256), 256, 256);
  double err_filtered = 0, err_point = 0;
  int n = 0;
  for (int row = 8; row < 248; row += 6)
    for (int col = 8; col < 248; col += 6) {
      const Vec2<double> ij = pixel_center<double>(col, row);
      auto hit = [&](Vec2<double> p) -> std::optional<Vec3<double>> {
        const Ray<double> r = ray_from_screen(cam, p);
        const double b = r.origin.dot(r.direction), c = r.origin.squaredNorm() - 1;
        if (b * b - c < 0) return std::nullopt;
        return Vec3<double>(r.origin + (-b - std::sqrt(b * b - c)) * r.direction);
      };
      const auto x = hit(ij);
      if (!x) continue;
      // Skip grazing pixels near the silhouette, where sub-pixel rays miss.
      const Ray<double> r = ray_from_screen(cam, ij);
      if (std::abs(r.direction.dot(*x)) < 0.3) continue;
      double truth = 0;
      int hits = 0;
      for (int a = 0; a < 16; ++a)
        for (int b = 0; b < 16; ++b)
          if (const auto xs = hit(Vec2<double>(col + (b + 0.5) / 16, row + (a + 0.5) / 16)))
            truth += solid_checker(sp.uvw(*xs)), ++hits;
      if (hits < 256) continue;
      truth /= hits;
      const ScreenTangents<double> st = screen_tangents(cam, *x);
      const Mat23<double> xh = slide_onto_surface(st.tij, st.tk, Vec3<double>(x->normalized()));
      const SolidTextureJacobian<double> j =
          solid_jacobian_from_surface_differentials(xh, sp.dxyz_duvw());
      ASSERT_TRUE(j.valid());
      const SolidSample s = filtered_solid_checker(sp.uvw(*x), j);
      ASSERT_EQ(s.status, Status::ok);
      err_filtered += std::abs(s.value - truth);
      err_point += std::abs(solid_checker(sp.uvw(*x)) - truth);
      ++n;
    }
  ASSERT_GT(n, 500);
  EXPECT_LT(err_filtered / n, 0.1);
  EXPECT_LT(err_filtered, 0.5 * err_point)
      << "filtered " << err_filtered / n << ", point " << err_point / n;
}

TEST(SolidTexture, BadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SolidTextureJacobian<double> j;
  j.duvw_dij.setConstant(0.1);
  j.status = Status::ok;
  EXPECT_EQ(filtered_solid_checker(Vec3<double>(nan, 0, 0), j).status, Status::non_finite_input);
  const SolidSample none =
      filtered_solid_checker(Vec3<double>(0.5, 0.5, 1.5), SolidTextureJacobian<double>{});
  EXPECT_EQ(none.status, Status::no_derivatives);
  EXPECT_EQ(none.value, 1);  // point-sampled
}

}  // namespace
}  // namespace dgtex
