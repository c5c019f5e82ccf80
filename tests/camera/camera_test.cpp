// The camera pipeline (§4): the builders against their definitions, the conventions of
// conventions.hpp §7–8 pinned (pixel centres, screen axes, handedness), and the seed's printed
// C (without c32) shown singular.
#include "dgtex/camera/camera.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

TEST(Camera, LookAtIsRigidRightHandedAndLooksAlongPlusZ) {
  auto g = test::rng(201);
  for (int k = 0; k < 1000; ++k) {
    const Vec3<double> eye = test::uniform_vector<3>(g, -5, 5);
    const Vec3<double> target = test::uniform_vector<3>(g, -5, 5);
    const Vec3<double> up = test::uniform_vector<3>(g, -1, 1);
    const auto v = look_at_view<double>(eye, target, up);
    ASSERT_TRUE(v.has_value());
    const Mat3<double> r = v->topLeftCorner<3, 3>();
    EXPECT_NEAR(r.determinant(), 1, 1e-12);  // rigid, right-handed
    EXPECT_LT((r.transpose() * r - Mat3<double>::Identity()).norm(), 1e-12);
    EXPECT_LT((eye.homogeneous() * *v).head<3>().norm(), 1e-12);  // the eye at the origin
    const Vec3<double> t = (target.homogeneous() * *v).head<3>();
    EXPECT_NEAR(t(2), (target - eye).norm(), 1e-12);  // the target on +z
    EXPECT_NEAR(t.head<2>().norm(), 0, 1e-12);
    // Up on screen is −y in camera space (y points down).
    const Vec3<double> u = ((eye + up).homogeneous() * *v).head<3>();
    EXPECT_LE(u(1), 1e-12);
  }
}

TEST(Camera, PerspectiveDepthRunsFromNearToFarAndTheEyeIsAtWZero) {
  const double n = 0.5, f = 20;
  const Mat4<double> c = perspective_projection<double>(1.0, 1.5, n, f);
  auto depth = [&](double z) {
    const Vec4<double> q = Vec4<double>(0.3, -0.2, z, 1) * c;
    return q(2) / q(3);
  };
  EXPECT_NEAR(depth(n), 0, 1e-15);
  EXPECT_NEAR(depth(f), 1, 1e-15);
  EXPECT_EQ((Vec4<double>(0, 0, 0, 1) * c)(3), 0);  // the eye: w = 0, k = ±∞ (§4)
  // The seed's printed C, with c32 dropped, is singular for every perspective camera.
  Mat4<double> printed = c;
  printed(3, 2) = 0;
  EXPECT_FALSE(make_camera<double>(printed).valid());
  EXPECT_EQ(make_camera<double>(printed).status, Status::singular);
  EXPECT_TRUE(make_camera<double>(c).valid());
}

TEST(Camera, OrthographicDepthRunsFromNearToFar) {
  const Mat4<double> c = orthographic_projection<double>(4, 3, 1, 11);
  EXPECT_NEAR((Vec4<double>(0, 0, 1, 1) * c)(2), 0, 1e-15);
  EXPECT_NEAR((Vec4<double>(0, 0, 11, 1) * c)(2), 1, 1e-15);
  EXPECT_EQ((Vec4<double>(1, 1, 5, 1) * c)(3), 1);
  EXPECT_NEAR((Vec4<double>(2, 0, 5, 1) * c)(0), 1, 1e-15);  // the window's right edge: x_ndc = 1
}

TEST(Camera, ScreenConventionsArePinned) {
  // conventions.hpp §8: origin top-left, i right, j down, pixel centres at +½.
  const int w = 640, h = 480;
  const auto view =
      look_at_view<double>(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0, 1, 0));
  ASSERT_TRUE(view.has_value());
  const Camera<double> cam = make_camera<double>(
      Mat4<double>::Identity(), *view, perspective_projection<double>(1.0, 4.0 / 3, 0.1, 10),
      screen_map<double>(w, h), w, h);
  ASSERT_TRUE(cam.valid());
  const auto centre = project(cam, Vec3<double>(0, 0, 5));  // on the optical axis
  EXPECT_NEAR(centre.ij(0), w / 2.0, 1e-12);
  EXPECT_NEAR(centre.ij(1), h / 2.0, 1e-12);
  const auto up = project(cam, Vec3<double>(0, 1, 5));    // world up → smaller j
  const auto left = project(cam, Vec3<double>(1, 0, 5));  // looking along +z with y up,
  EXPECT_LT(up.ij(1), h / 2.0);                           // +x is on the left: smaller i
  EXPECT_LT(left.ij(0), w / 2.0);
  EXPECT_EQ(pixel_center<double>(0, 0), Vec2<double>(0.5, 0.5));
  EXPECT_EQ(pixel_center<double>(639, 479), Vec2<double>(639.5, 479.5));
  // The image's corners are the NDC corners ±1.
  const Mat4<double> s = screen_map<double>(w, h);
  EXPECT_EQ((Vec4<double>(-1, -1, 0, 1) * s).head<2>(), Vec2<double>(0, 0));
  EXPECT_EQ((Vec4<double>(1, 1, 0, 1) * s).head<2>(), Vec2<double>(w, h));
}

TEST(Camera, PipelineOrderIsMVCSAndBIsTheInverse) {
  auto g = test::rng(202);
  Mat4<double> m = Mat4<double>::Identity();
  m.topLeftCorner<3, 3>() << 1.2, 0.1, 0, -0.2, 0.9, 0.3, 0, 0.1, 1.1;  // non-rigid model map
  m.row(3) << 0.3, -0.1, 0.2, 1;
  const auto v =
      look_at_view<double>(Vec3<double>(1, 2, -6), Vec3<double>(0, 0, 0), Vec3<double>(0, 1, 0));
  const Mat4<double> c = perspective_projection<double>(0.8, 1.5, 0.1, 100);
  const Mat4<double> s = screen_map<double>(300, 200);
  const Camera<double> cam = make_camera<double>(m, *v, c, s, 300, 200);
  for (int k = 0; k < 100; ++k) {
    Vec4<double> p;
    p << test::uniform_vector<3>(g, -1, 1), 1;
    const Vec4<double> stepwise = (((p * m) * *v) * c) * s;  // q = p·M·V·C·S, in that order
    EXPECT_LT((p * cam.screen_from_world - stepwise).norm(), 1e-12 * stepwise.norm());
  }
  EXPECT_LT((cam.screen_from_world * cam.world_from_screen - Mat4<double>::Identity()).norm(),
            1e-12);
}

TEST(Camera, DegenerateInputsAreReported) {
  const Vec3<double> p(1, 2, 3);
  EXPECT_FALSE(look_at_view<double>(p, p, Vec3<double>(0, 1, 0)).has_value());  // eye = target
  EXPECT_FALSE(look_at_view<double>(p, p + Vec3<double>(0, 2, 0), Vec3<double>(0, 1, 0)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(look_at_view<double>(Vec3<double>(nan, 0, 0), p, Vec3<double>(0, 1, 0)));
  Mat4<double> bad = Mat4<double>::Identity();
  bad(1, 2) = nan;
  EXPECT_EQ(make_camera<double>(bad).status, Status::non_finite_input);
  EXPECT_EQ(make_camera<double>(Mat4<double>(Mat4<double>::Zero())).status, Status::singular);
}

TEST(Camera, ProjectReportsPointsBehindAndAtTheEye) {
  const auto v =
      look_at_view<double>(Vec3<double>(0, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0, 1, 0));
  const Camera<double> cam = make_camera<double>(Mat4<double>::Identity(), *v,
                                                 perspective_projection<double>(1, 1, 0.1, 10),
                                                 screen_map<double>(100, 100), 100, 100);
  EXPECT_TRUE(project(cam, Vec3<double>(0, 0, 2)).valid());
  EXPECT_EQ(project(cam, Vec3<double>(0, 0, -2)).status, Status::behind_eye);
  EXPECT_EQ(project(cam, Vec3<double>(1, 1, 0)).status, Status::at_infinity);  // in the eye plane
  EXPECT_EQ(project(cam, Vec3<double>(std::numeric_limits<double>::infinity(), 0, 1)).status,
            Status::non_finite_input);
}

TEST(Camera, FloatCamerasAreInvertedOnTheirScaledMatrix) {
  // A float camera mixes a ~1000 screen-map scale with a 0.1 near plane: an LU threshold
  // relative to the largest pivot calls it singular unless the matrix is equilibrated. A
  // 1920×1080 perspective at near 0.1, far 1000 and 4800 random cameras: valid, and B = A⁻¹ to
  // float precision.
  auto g = test::rng(2026);
  for (int k = 0; k <= 4800; ++k) {
    Vec3<double> eye(0, -20, 0), target(0, 0, 0);
    double fov = 0.8, near = 0.1, far = 1000;
    int w = 1920, h = 1080;
    if (k > 0) {
      eye = test::uniform_vector<3>(g, -50, 50);
      target = test::uniform_vector<3>(g, -5, 5);
      fov = test::uniform(g, 0.2, 2.5), near = test::uniform(g, 0.01, 1);
      far = near * test::uniform(g, 10, 1e5);
      w = int(test::uniform(g, 16, 4096)), h = int(test::uniform(g, 16, 4096));
    }
    const auto cf =
        look_at_perspective<float>(eye.cast<float>(), target.cast<float>(), Vec3<float>(0, 0, 1),
                                   float(fov), w, h, float(near), float(far));
    const auto cd =
        look_at_perspective<double>(eye, target, Vec3<double>(0, 0, 1), fov, w, h, near, far);
    ASSERT_TRUE(cf && cd);
    ASSERT_TRUE(cf->valid()) << "camera " << k;
    // B·A = I to float precision, normwise: ‖BA − I‖ ≤ c ε ‖B‖‖A‖, what a backward-stable
    // inverse gives (the depth column of a far/near = 10⁵ camera is ill-conditioned in any
    // precision; what must not happen is "singular").
    const Mat4<double> a = cf->screen_from_world.cast<double>();
    const Mat4<double> b = cf->world_from_screen.cast<double>();
    const auto inf_norm = [](const Mat4<double>& m) {
      return m.cwiseAbs().rowwise().sum().maxCoeff();
    };
    ASSERT_LE(inf_norm(b * a - Mat4<double>::Identity()), 64 * 6e-8 * inf_norm(b) * inf_norm(a))
        << "camera " << k;
  }
}

TEST(Camera, APointSoFarOutThatItOverflowsIsNotValid) {
  const auto cam = look_at_perspective<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0),
                                               Vec3<double>(0, 1, 0), 1.0, 64, 64);
  ASSERT_TRUE(cam && cam->valid());
  const ScreenPoint<double> p = project(*cam, Vec3<double>(1e308, 1e308, 1e308));
  EXPECT_EQ(p.status, Status::non_finite_result);
  EXPECT_TRUE(std::isfinite(p.ij(0)) && std::isfinite(p.k) && std::isfinite(p.w));
  EXPECT_TRUE(project(*cam, Vec3<double>(1e3, 2e3, 1e4)).valid());
}

TEST(Camera, BuildersOutsideTheirRangeMakeNoCamera) {
  // fov ≤ 0 or ≥ π, aspect ≤ 0, near ≤ 0, near ≥ far, negative sizes: no valid camera.
  const Mat4<double> v =
      *look_at_view<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0), Vec3<double>(0, 1, 0));
  const Mat4<double> screen = screen_map<double>(64, 48);
  const auto camera = [&](const Mat4<double>& c, const Mat4<double>& s) {
    return make_camera<double>(Mat4<double>::Identity(), v, c, s, 64, 48);
  };
  EXPECT_TRUE(camera(perspective_projection<double>(1, 4.0 / 3, 0.1, 100), screen).valid());
  for (const Mat4<double>& c : {perspective_projection<double>(-1, 4.0 / 3, 0.1, 100),
                                perspective_projection<double>(3.2, 4.0 / 3, 0.1, 100),
                                perspective_projection<double>(1, -1, 0.1, 100),
                                perspective_projection<double>(1, 4.0 / 3, -0.1, 100),
                                perspective_projection<double>(1, 4.0 / 3, 10, 1),
                                orthographic_projection<double>(-2, 2, 0.1, 100),
                                orthographic_projection<double>(2, 2, 5, 5)}) {
    EXPECT_TRUE(c.array().isNaN().all());
    EXPECT_EQ(camera(c, screen).status, Status::non_finite_input);
  }
  EXPECT_TRUE(screen_map<double>(-5, 10).array().isNaN().all());
  EXPECT_EQ(
      camera(perspective_projection<double>(1, 1, 0.1, 100), screen_map<double>(-5, 10)).status,
      Status::non_finite_input);
  EXPECT_FALSE(look_at_perspective<double>(Vec3<double>(0, 0, -5), Vec3<double>(0, 0, 0),
                                           Vec3<double>(0, 1, 0), 1.0, 0, 48)
                   .has_value());
}

}  // namespace
}  // namespace dgtex
