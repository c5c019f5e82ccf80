// Rays (§5): every point of a generated ray projects back to its screen point (cases 1, 2, 3),
// orientation into the scene, the Möbius forms (§5.2, §5.3) exactly, the ray through a world
// point (§5.4) against finite differences of unproject in k, and the impossible case 4.
#include "dgtex/camera/ray.hpp"

#include <gtest/gtest.h>

#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

using test::CameraKind;

template <class S>
class RayTest : public ::testing::Test {};
TYPED_TEST_SUITE(RayTest, test::Scalars);

/// Reverse-Z with an infinite far plane: k = n/z (k = 1 at the near plane, → 0 at infinity).
Mat4<double> reverse_infinite_projection(double fov, double aspect, double near) {
  Mat4<double> c = Mat4<double>::Zero();
  c(1, 1) = 1 / std::tan(fov / 2);
  c(0, 0) = c(1, 1) / aspect;
  c(2, 3) = 1;     // w = z
  c(3, 2) = near;  // k·w = n
  return c;
}

TYPED_TEST(RayTest, RayPointsProjectBackToTheirPixel) {
  using S = TypeParam;
  const double tol = test::tolerance<S>(1e-9, 2e-2);  // pixels
  auto g = test::rng(211);
  for (CameraKind kind : {CameraKind::perspective, CameraKind::orthographic, CameraKind::oblique}) {
    int done = 0;
    while (done < 1000) {
      const auto cd = test::random_camera(g, kind, Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
      if (!cd) continue;
      const Camera<S> cam = make_camera<S>(cd->screen_from_world.template cast<S>());
      const Vec2<S> ij = test::uniform_box(g, {0, 640}, {0, 480}).template cast<S>();
      const Ray<S> ray = ray_from_screen(cam, ij);
      ASSERT_TRUE(ray.valid());
      EXPECT_EQ(ray.ray_case,
                kind == CameraKind::perspective ? RayCase::perspective : RayCase::parallel);
      EXPECT_NEAR(double(ray.direction.norm()), 1, 1e-6);
      for (double t : {0.5, 2.0, 7.0}) {
        const Vec3<double> x = (ray.origin + S(t) * ray.direction).template cast<double>();
        const ScreenPoint<double> p = project(*cd, x);
        ASSERT_TRUE(p.valid()) << "t > 0 must be in front of the eye";
        ASSERT_LT((p.ij - ij.template cast<double>()).norm(), tol);
      }
      ++done;
    }
  }
}

TEST(RayTest, ReverseInfiniteZIsCaseThree) {
  // formulas.md §5.1: case 3 is b23 ≠ 0, c_w = 0 (the seed prints b23 = 0, which divides by 0).
  const auto v =
      look_at_view<double>(Vec3<double>(1, 2, 3), Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
  const Camera<double> cam =
      make_camera<double>(Mat4<double>::Identity(), *v, reverse_infinite_projection(1.0, 1.5, 0.1),
                          screen_map<double>(300, 200), 300, 200);
  ASSERT_TRUE(cam.valid());
  auto g = test::rng(212);
  for (int k = 0; k < 1000; ++k) {
    const Vec2<double> ij = test::uniform_box(g, {0, 300}, {0, 200});
    EXPECT_NEAR(screen_row(cam, ij)(3), 0, 1e-12);  // c_w = 0 at every pixel
    const Ray<double> ray = ray_from_screen(cam, ij);
    ASSERT_TRUE(ray.valid());
    EXPECT_EQ(ray.ray_case, RayCase::reverse_infinite);
    EXPECT_LT((ray.origin - Vec3<double>(1, 2, 3)).norm(), 1e-12);  // from the eye
    for (double t : {0.5, 5.0, 500.0}) {
      const ScreenPoint<double> p = project(cam, Vec3<double>(ray.origin + t * ray.direction));
      ASSERT_TRUE(p.valid());
      ASSERT_LT((p.ij - ij).norm(), 1e-8);
    }
  }
}

TEST(RayTest, CaseFourIsAnError) {
  // A = B = the permutation swapping x and w: b03 = 1, b13 = b23 = b33 = 0, so on the screen
  // line i = 0, [i j k 1]·B has w ≡ 0 for every k.
  Mat4<double> a = Mat4<double>::Zero();
  a(0, 3) = a(3, 0) = a(1, 1) = a(2, 2) = 1;
  const Camera<double> cam = make_camera<double>(a);
  ASSERT_TRUE(cam.valid());
  const Ray<double> ray = ray_from_screen(cam, Vec2<double>(0, 3));
  EXPECT_EQ(ray.status, Status::at_infinity);
  EXPECT_EQ(ray.direction, Vec3<double>::Zero());
}

TEST(RayTest, MoebiusParametrizationsAreExact) {
  auto g = test::rng(213);
  for (int k = 0; k < 1000; ++k) {
    const auto cam = test::random_camera(g, CameraKind::perspective, Vec3<double>(0, 0, 0),
                                         Vec3<double>(0, 0, 1));
    if (!cam) continue;
    const Vec2<double> ij = test::uniform_box(g, {0, 640}, {0, 480});
    const double depth = test::uniform(g, 0, 1);
    const Vec3<double> x = *unproject(*cam, ij, depth);
    const Vec4<double> c = screen_row(*cam, ij);
    const Mat4<double>& b = cam->world_from_screen;
    const Vec3<double> b2 = b.block<1, 3>(2, 0), e = b2 / b(2, 3), p0 = c.head<3>() / c(3);
    // §5.2: x = e + t (c_xyz − c_w e), t = 1/(b23 k + c_w).
    const double t52 = ray_parameter_52(*cam, ij, depth);
    EXPECT_LT((e + t52 * (c.head<3>() - c(3) * e) - x).norm(), 1e-9 * x.norm());
    EXPECT_NEAR(depth_from_ray_parameter_52(*cam, ij, t52), depth, 1e-9);
    // §5.3: x = p0 + t (b2 − b23 p0), t = k/(b23 k + c_w).
    const double t53 = ray_parameter_53(*cam, ij, depth);
    EXPECT_LT((p0 + t53 * (b2 - b(2, 3) * p0) - x).norm(), 1e-9 * x.norm());
    EXPECT_NEAR(depth_from_ray_parameter_53(*cam, ij, t53), depth, 1e-9);
  }
}

TEST(RayTest, RayThroughAWorldPointFollowsDxDk) {
  // §5.4: the direction is ∂x/∂k at constant (i, j), checked by FD of unproject in k, and the
  // whole ray stays on the point's pixel.
  auto g = test::rng(214);
  for (CameraKind kind : {CameraKind::perspective, CameraKind::orthographic, CameraKind::oblique}) {
    for (int k = 0; k < 300; ++k) {
      const auto cam = test::random_camera(g, kind, Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1));
      if (!cam) continue;
      const Vec3<double> x0 = test::uniform_vector<3>(g, -1, 1);
      const ScreenPoint<double> sp = project(*cam, x0);
      if (!sp.valid()) continue;
      const Ray<double> ray = ray_through_world_point(*cam, x0);
      ASSERT_TRUE(ray.valid());
      const Vec3<double> dxdk =
          test::derivative([&](double h) { return *unproject(*cam, sp.ij, sp.k + h); }, 1e-4);
      EXPECT_LT((ray.direction - dxdk.normalized()).norm(), 1e-7);
      const ScreenPoint<double> far = project(*cam, Vec3<double>(x0 + 3 * ray.direction));
      EXPECT_LT((far.ij - sp.ij).norm(), 1e-8);
      EXPECT_GT(far.k, sp.k);  // into the scene
    }
  }
}

TEST(RayTest, BadInputs) {
  auto g = test::rng(215);
  std::optional<Camera<double>> cam;
  while (!cam)
    cam = test::random_camera(g, CameraKind::perspective, Vec3<double>(0, 0, 0),
                              Vec3<double>(0, 0, 1));
  ASSERT_TRUE(cam.has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ray_from_screen(*cam, Vec2<double>(nan, 1)).status, Status::non_finite_input);
  EXPECT_EQ(ray_through_world_point(*cam, Vec3<double>(nan, 0, 0)).status,
            Status::non_finite_input);
  Camera<double> singular = make_camera<double>(Mat4<double>(Mat4<double>::Zero()));
  EXPECT_EQ(ray_from_screen(singular, Vec2<double>(1, 1)).status, Status::singular);
  // A point behind the eye.
  const Vec3<double> e = cam->world_from_screen.block<1, 3>(2, 0) / cam->world_from_screen(2, 3);
  const Ray<double> fwd = ray_from_screen(*cam, Vec2<double>(320, 240));
  EXPECT_EQ(ray_through_world_point(*cam, Vec3<double>(e - 2 * fwd.direction)).status,
            Status::behind_eye);
}

TEST(RayBadInput, AWorldPointSoFarOutThatItOverflowsIsNotValid) {
  const auto cam = look_at_perspective<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0),
                                               Vec3<double>(0, 1, 0), 1.0, 64, 64);
  ASSERT_TRUE(cam && cam->valid());
  const Ray<double> r = ray_through_world_point(*cam, Vec3<double>(1e308, -1e308, 1e308));
  EXPECT_EQ(r.status, Status::non_finite_result);
  EXPECT_TRUE(r.direction.allFinite() && r.origin.allFinite());
  EXPECT_TRUE(ray_through_world_point(*cam, Vec3<double>(1, 2, 30)).valid());
}

}  // namespace
}  // namespace dgtex
