// The camera wavefront (§6): ray differentials against central differences of the actual rays
// (origin on the near plane, unit direction) for perspective, orthographic and oblique cameras;
// the curvature tensor Q = −X₂⁻¹D₂ against the corrected closed form κ = b23/|g| = −1/d
// (umbilic) and 0 for parallel cameras; transfer κ/(1 − tκ); the seed's printed §6 and §12.1
// curvatures shown wrong off-axis.
#include "dgtex/camera/wavefront.hpp"

#include <gtest/gtest.h>

#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

using test::CameraKind;

template <class S>
class WavefrontTest : public ::testing::Test {};
TYPED_TEST_SUITE(WavefrontTest, test::Scalars);

TYPED_TEST(WavefrontTest, DifferentialsMatchFiniteDifferencesOfRays) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-7, 2e-3);
  auto g = test::rng(221);
  for (CameraKind kind : {CameraKind::perspective, CameraKind::orthographic, CameraKind::oblique}) {
    int done = 0;
    while (done < 1000) {
      const auto cd = test::random_camera(g, kind, Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
      if (!cd) continue;
      const Camera<S> cam = make_camera<S>(cd->screen_from_world.template cast<S>());
      const Vec2<double> ij = test::uniform_box(g, {0, 640}, {0, 480});
      const RayDifferentials<S> r = camera_ray_differentials(cam, ij.cast<S>().eval());
      ASSERT_TRUE(r.valid());
      auto origin = [&](double di, double dj) {
        return *unproject(*cd, Vec2<double>(ij(0) + di, ij(1) + dj), 0.0);  // the near plane
      };
      auto direction = [&](double di, double dj) {
        return ray_from_screen(*cd, Vec2<double>(ij(0) + di, ij(1) + dj)).direction;
      };
      Mat23<double> x, d;
      x << test::derivative([&](double t) { return origin(t, 0); }),
          test::derivative([&](double t) { return origin(0, t); });
      d << test::derivative([&](double t) { return direction(t, 0); }),
          test::derivative([&](double t) { return direction(0, t); });
      ASSERT_LT((r.origin.template cast<double>() - origin(0, 0)).norm(),
                tol * origin(0, 0).norm() + tol);
      ASSERT_LE((r.dorigin_dij.template cast<double>() - x).norm(), tol * x.norm());
      ASSERT_LE((r.ddirection_dij.template cast<double>() - d).norm(),
                tol * std::max(d.norm(), 1e-3));
      ++done;
    }
  }
}

TEST(WavefrontTest, PinholeWavefrontIsUmbilicWithCurvatureMinusOneOverDistance) {
  auto g = test::rng(222);
  for (int k = 0; k < 1000; ++k) {
    const auto cam = test::random_camera(g, CameraKind::perspective, Vec3<double>(0, 0, 0),
                                         Vec3<double>(0, 0, 1));
    if (!cam) continue;
    const Vec2<double> ij = test::uniform_box(g, {0, 640}, {0, 480});
    const auto r = camera_ray_differentials(*cam, ij);
    const Mat4<double>& b = cam->world_from_screen;
    const Vec3<double> e = b.block<1, 3>(2, 0) / b(2, 3);
    const double d0 = (r.origin - e).norm();
    const auto q = wavefront_curvature(r);
    ASSERT_TRUE(q.valid());
    EXPECT_LT((q.q - Mat2<double>(-Mat2<double>::Identity() / d0)).norm(), 1e-9 / d0);
    EXPECT_NEAR(*camera_wavefront_curvature(*cam, ij), -1 / d0, 1e-12 / d0);  // b23/|g|
    // Transfer: κ(t) = κ/(1 − tκ) = −1/(d0 + t).
    const double t = test::uniform(g, 0.5, 10);
    const auto qt = wavefront_curvature(r, t);
    EXPECT_LT((qt.q - Mat2<double>(-Mat2<double>::Identity() / (d0 + t))).norm(), 1e-9 / d0);
    // At the eye every ray meets: no curvature tensor.
    EXPECT_EQ(wavefront_curvature(r, -d0).status, Status::singular);
  }
}

TEST(WavefrontTest, ParallelWavefrontsAreFlat) {
  auto g = test::rng(223);
  for (CameraKind kind : {CameraKind::orthographic, CameraKind::oblique}) {
    for (int k = 0; k < 300; ++k) {
      const auto cam = test::random_camera(g, kind, Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
      if (!cam) continue;
      const Vec2<double> ij = test::uniform_box(g, {0, 640}, {0, 480});
      const auto q = wavefront_curvature(camera_ray_differentials(*cam, ij), 3.0);
      ASSERT_TRUE(q.valid());
      EXPECT_LT(q.q.norm(), 1e-12);
      EXPECT_NEAR(*camera_wavefront_curvature(*cam, ij), 0, 1e-12);  // b23 = 0 up to rounding
    }
  }
}

TEST(WavefrontTest, SeedsPrintedCurvaturesAreWrongOffAxis) {
  // §6's 1/(1 − (J·n)²/J·J) and §12.1's (1 − (J·n)²/J·J) factors on b23/|g|, at the screen
  // corner of a wide camera, against the measured −1/d.
  const auto v =
      look_at_view<double>(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0, 1, 0));
  const Camera<double> cam = make_camera<double>(Mat4<double>::Identity(), *v,
                                                 perspective_projection<double>(1.6, 1.5, 1, 100),
                                                 screen_map<double>(600, 400), 600, 400);
  const Vec2<double> corner(0, 0);
  const auto r = camera_ray_differentials(cam, corner);
  const double truth = wavefront_curvature(r).q(0, 0);
  const double kappa = *camera_wavefront_curvature(cam, corner);
  const Vec3<double> ji = r.dorigin_dij.row(0);
  const double f = ji.dot(r.direction) * ji.dot(r.direction) / ji.squaredNorm();
  EXPECT_NEAR(kappa, truth, 1e-12);
  EXPECT_GT(std::abs(kappa / (1 - f) - truth), 0.1 * std::abs(truth));  // §6 as printed
  EXPECT_GT(std::abs(kappa * (1 - f) - truth), 0.1 * std::abs(truth));  // §12.1 as printed
  // On the axis all three agree (formulas.md [6-axis]).
  const auto ra = camera_ray_differentials(cam, Vec2<double>(300, 200));
  const Vec3<double> ja = ra.dorigin_dij.row(0);
  EXPECT_NEAR(ja.dot(ra.direction), 0, 1e-12);
}

TEST(WavefrontTest, ReverseInfiniteCameraStartsAtTheEye) {
  Mat4<double> c = Mat4<double>::Zero();
  c(0, 0) = c(1, 1) = 1;
  c(2, 3) = 1;
  c(3, 2) = 0.1;
  const auto v =
      look_at_view<double>(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0, 1, 0));
  const Camera<double> cam =
      make_camera<double>(Mat4<double>::Identity(), *v, c, screen_map<double>(100, 100), 100, 100);
  const auto r = camera_ray_differentials(cam, Vec2<double>(20, 30));
  ASSERT_TRUE(r.valid());
  EXPECT_LT(r.origin.norm(), 1e-12);
  EXPECT_EQ(r.dorigin_dij, Mat23<double>::Zero());
  EXPECT_FALSE(camera_wavefront_curvature(cam, Vec2<double>(20, 30)).has_value());
  // A distance t along, it is the pinhole's −1/t.
  EXPECT_NEAR(wavefront_curvature(r, 4.0).q(0, 0), -0.25, 1e-12);
}

TEST(WavefrontBadInput, AnInfinitePixelHasNoCurvature) {
  const auto cam = look_at_perspective<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0),
                                               Vec3<double>(0, 1, 0), 1.0, 64, 64);
  ASSERT_TRUE(cam && cam->valid());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(camera_wavefront_curvature(*cam, Vec2<double>(inf, 3)).has_value());
  EXPECT_FALSE(camera_wavefront_curvature(*cam, Vec2<double>(std::nan(""), 3)).has_value());
  const auto k = camera_wavefront_curvature(*cam, Vec2<double>(32, 32));
  ASSERT_TRUE(k.has_value());
  EXPECT_TRUE(std::isfinite(*k));
}

}  // namespace
}  // namespace dgtex
