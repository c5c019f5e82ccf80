// The lat-long environment against independent values: its (u,v) against OpenImageIO's y-up
// formula written out here (and turned by the rotation), the inverse map, ∂(u,v)/∂R against
// finite differences; the footprint a mirror sphere gives a lookup (Igehy's reflected
// differentials through coords()) against finite differences of the reflected direction, each
// ray cast and reflected in closed form here; importance sampling — the pdf integrates to 1,
// sample() is consistent with pdf() and radiance(), and the irradiance estimate converges to
// the texel-by-texel sum; filtering keeps a constant and is continuous across the seam; and
// every bad input is refused with its reason.
#include "dgtex/shading/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double pi = std::numbers::pi;

Image random_latlong(std::mt19937_64& g, int h) {
  Image im = make_image(2 * h, h, 3);
  for (float& t : im.texels)
    t = float(test::uniform(g, 0, 1) * test::uniform(g, 0, 4));  // HDR-ish, some bright
  return im;
}

Vec3<double> random_direction(std::mt19937_64& g) {
  const double z = test::uniform(g, -1, 1), phi = test::uniform(g, 0, 2 * pi);
  const double r = std::sqrt(1 - z * z);
  return Vec3<double>(r * std::cos(phi), r * std::sin(phi), z);
}

TEST(Environment, CoordinatesAreOpenImageIOsYUpLatLongTurnedByTheRotation) {
  auto g = test::rng(3101);
  const Image im = random_latlong(g, 8);
  for (const double degrees : {0.0, 37.0, -120.0}) {
    const Environment env(im, degrees);
    const double t = degrees * pi / 180;
    for (int k = 0; k < 200; ++k) {
      const Vec3<double> d = random_direction(g) * test::uniform(g, 0.5, 3);
      // The map reads the unrotated picture at d turned back by −θ about +y.
      const double x = std::cos(t) * d(0) - std::sin(t) * d(2);
      const double z = std::sin(t) * d(0) + std::cos(t) * d(2);
      const double s = std::atan2(-x, z) / (2 * pi) + 0.5;
      const double tt = 0.5 - std::atan2(d(1), std::hypot(z, x)) / pi;
      const MapSample<double> ms = env.coords(d);
      ASSERT_TRUE(ms.valid());
      const double du = std::remainder(ms.uv(0) - s, 1.0);
      EXPECT_NEAR(du, 0, 1e-12) << degrees;
      EXPECT_NEAR(ms.uv(1), 1 - tt, 1e-12) << degrees;  // v = 1 − t (v up)
      EXPECT_LT((env.direction(ms.uv) - d.normalized()).norm(), 1e-12);
      for (int a = 0; a < 3; ++a) {
        if (std::abs(s - 0.5) > 0.49) continue;  // keep finite differences off the seam
        const Vec3<double> e = Vec3<double>::Unit(a);
        const Vec2<double> fd = test::derivative(
            [&](double h) { return env.coords(Vec3<double>(d + h * e)).uv; }, 1e-5);
        EXPECT_LT((ms.duv_dxyz.row(a) - fd).norm(), 1e-6 * (1 + fd.norm())) << a;
      }
    }
  }
  // The centre column looks along +z, the top row straight up.
  const Environment env(im);
  EXPECT_NEAR(env.coords(Vec3<double>(0, 0, 1)).uv(0), 0.5, 1e-15);
  EXPECT_LT(env.coords(Vec3<double>(0.3, 0, 1)).uv(0), 0.5);  // u grows towards −x
  EXPECT_FALSE(env.coords(Vec3<double>(0, 2, 0)).valid());    // a pole
}

TEST(Environment, AMirrorSpheresFootprintIsTheDerivativeOfTheReflectedDirection) {
  // A camera looking at a mirror sphere: the lookup's J = ∂R/∂(i,j) · ∂(u,v)/∂R, with ∂R/∂(i,j)
  // from Igehy's reflected differentials, against central differences of (u,v) of the
  // direction reflected at the sphere, cast in closed form at neighbouring screen points.
  auto g = test::rng(3102);
  const Environment env(random_latlong(g, 16), 25);
  const Vec3<double> eye(0.3, 0.8, 5), c(0, 0, 0);
  const double radius = 1.2;
  const Camera<double> cam = *look_at_perspective(eye, c, Vec3<double>(0, 1, 0), 0.5, 320, 240);
  const auto reflected = [&](const Vec2<double>& ij, Vec3<double>* x_out = nullptr,
                             Vec3<double>* n_out = nullptr) {
    const RayDifferentials<double> r = camera_ray_differentials(cam, ij);
    const Vec3<double> o = r.origin - c;
    const double b = o.dot(r.direction), q = o.squaredNorm() - radius * radius;
    const double t = -b - std::sqrt(b * b - q);
    const Vec3<double> x = r.origin + t * r.direction, n = (x - c) / radius;
    if (x_out) *x_out = x, *n_out = n;
    return Vec3<double>(r.direction - 2 * r.direction.dot(n) * n);
  };
  int checked = 0;
  for (int k = 0; k < 60; ++k) {
    const Vec2<double> ij(test::uniform(g, 110, 210), test::uniform(g, 70, 170));
    Vec3<double> x, n;
    const Vec3<double> r = reflected(ij, &x, &n);
    if (!std::isfinite(r(0))) continue;  // missed the sphere
    const RayDifferentials<double> cr = camera_ray_differentials(cam, ij);
    Interface<double> s;
    s.position = x;
    s.normal = n;
    s.dndx = (Mat3<double>::Identity() - n.transpose() * n) / radius;  // convex towards the ray
    s.status = Status::ok;
    const RayDifferentials<double> out = reflect(advance(cr, (x - cr.origin).norm()), s);
    ASSERT_TRUE(out.valid());
    const MapSample<double> ms = env.coords(out.direction);
    const Mat2<double> j = out.ddirection_dij * ms.duv_dxyz;
    if (std::abs(ms.uv(0) - 0.5) > 0.45) continue;  // off the seam
    for (int a = 0; a < 2; ++a) {
      const Vec2<double> e = Vec2<double>::Unit(a);
      const Vec2<double> fd = test::derivative(
          [&](double h) { return env.coords(reflected(Vec2<double>(ij + h * e))).uv; }, 1e-2);
      EXPECT_LT((j.row(a) - fd).norm(), 1e-6 * (1 + fd.norm())) << ij << " axis " << a;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(Environment, ImportanceSamplingIsConsistentAndConverges) {
  auto g = test::rng(3103);
  const Environment env(random_latlong(g, 32), 70, 2.5);
  // The pdf integrates to 1 over the sphere (midpoint rule in (u, v): dω = 2π² sin θ du dv).
  double mass = 0;
  const int nu = 512, nv = 256;
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) {
      const Vec2<double> uv((a + 0.5) / nu, (b + 0.5) / nv);
      const double sin_theta = std::sin(pi * uv(1));
      mass += env.pdf(env.direction(uv)) * 2 * pi * pi * sin_theta / (nu * nv);
    }
  EXPECT_NEAR(mass, 1, 1e-3);
  // The irradiance at a normal, texel by texel (each texel's solid angle and cos at its
  // centre, finely subdivided) against the sampled estimate.
  const Vec3<double> normal = Vec3<double>(0.3, 0.9, -0.2).normalized();
  Vec3<double> exact = Vec3<double>::Zero();
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) {
      const Vec2<double> uv((a + 0.5) / nu, (b + 0.5) / nv);
      const Vec3<double> d = env.direction(uv);
      const double cos = std::max(0.0, d.dot(normal));
      exact += env.radiance(d) * cos * 2 * pi * pi * std::sin(pi * uv(1)) / (nu * nv);
    }
  Vec3<double> est = Vec3<double>::Zero();
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const Environment::Sample s =
        env.sample(Vec2<double>(test::uniform(g, 0, 1), test::uniform(g, 0, 1)));
    ASSERT_GT(s.pdf, 0);
    ASSERT_NEAR(s.direction.norm(), 1, 1e-12);
    ASSERT_NEAR(s.pdf, env.pdf(s.direction), 1e-9 * s.pdf);
    ASSERT_EQ(s.radiance, env.radiance(s.direction));
    est += s.radiance * std::max(0.0, s.direction.dot(normal)) / s.pdf;
  }
  est /= n;
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(est(c) / exact(c), 1, 0.01) << c;
  // A black map has nothing to sample.
  const Environment black(make_image(8, 4, 3));
  EXPECT_EQ(black.sample(Vec2<double>(0.5, 0.5)).pdf, 0);
  EXPECT_EQ(black.pdf(Vec3<double>(1, 0, 0)), 0);
}

TEST(Environment, FilteringKeepsAConstantAndIsContinuousAcrossTheSeam) {
  Image flat = make_image(64, 32, 3);
  for (std::size_t k = 0; k < flat.texels.size(); ++k)
    flat.texels[k] = float(0.25 * (1 + k % 3));
  const Environment c(flat, 0, 2);
  auto g = test::rng(3104);
  for (int k = 0; k < 50; ++k) {
    const Vec3<double> d = random_direction(g);
    Mat23<double> dr;
    dr << random_direction(g) * 0.05, random_direction(g) * 0.02;
    const Vec3<double> v = c.lookup(d, dr);
    EXPECT_NEAR(v(0), 0.5, 1e-5);
    EXPECT_NEAR(v(2), 1.5, 1e-5);
  }
  // Either side of the seam (u = 0 ↔ 1 behind, along −z) a wide footprint reads the same.
  const Environment env(random_latlong(g, 32));
  Mat23<double> dr;
  dr << 0.08, 0, 0, 0, 0.08, 0;
  const Vec3<double> left = env.lookup(Vec3<double>(1e-4, 0.2, -1), dr);
  const Vec3<double> right = env.lookup(Vec3<double>(-1e-4, 0.2, -1), dr);
  EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 0.02 * left.maxCoeff());
  // OpenImageIO's call shape is the same lookup.
  EXPECT_EQ(env.lookup(Vec3<double>(0.4, 0.1, 1), dr.row(0), dr.row(1)),
            env.lookup(Vec3<double>(0.4, 0.1, 1), dr));
  // At a pole the lookup falls back to bilinear and says so.
  Status st = Status::ok;
  const Vec3<double> pole = env.lookup(Vec3<double>(0, 1, 0), dr, {}, &st);
  EXPECT_EQ(st, Status::pole);
  EXPECT_TRUE(pole.allFinite());
}

TEST(Environment, AWidenedFootprintAddsTheSpreadToItsCovariance) {
  auto g = test::rng(3105);
  for (int k = 0; k < 20; ++k) {
    const Vec3<double> r = random_direction(g);
    // A footprint ⊥ r (as a unit direction's derivative is).
    Mat23<double> dr;
    for (int a = 0; a < 2; ++a) {
      const Vec3<double> v = random_direction(g) * test::uniform(g, 0, 0.1);
      dr.row(a) = v - v.dot(r) * r;
    }
    const double var = test::uniform(g, 0, 0.05), sp = 1.0 / 12;
    const Mat23<double> a = widened_direction_footprint(dr, r, var, sp);
    const Mat3<double> want =
        sp * dr.transpose() * dr + var * (Mat3<double>::Identity() - r.transpose() * r);
    EXPECT_LT((sp * a.transpose() * a - want).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a * r.transpose()).norm(), 1e-12);  // rows ⊥ r
  }
  // No spread: the same ellipse (AᵀA = drᵀdr).
  const Vec3<double> r(0, 0, 1);
  Mat23<double> dr;
  dr << 0.02, 0.01, 0, -0.005, 0.03, 0;
  const Mat23<double> a = widened_direction_footprint(dr, r, 0, 0.1);
  EXPECT_LT((a.transpose() * a - dr.transpose() * dr).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Environment, BadInputIsRefusedWithItsReason) {
  const auto why = [](Image im, double rot = 0, double intensity = 1) -> std::string {
    try {
      Environment e(std::move(im), rot, intensity);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(why(make_image(30, 16, 3)).find("2:1"), std::string::npos);
  Image neg = make_image(8, 4, 3);
  for (float& t : neg.texels)
    t = 1;
  neg.at(5, 2, 1) = -0.5f;
  EXPECT_NE(why(neg).find("negative texel at (5, 2) channel 1: -0.5"), std::string::npos)
      << why(neg);
  // Codec ringing (within 5 % of the mean) reads as 0, and is counted.
  neg.at(5, 2, 1) = -0.04f;
  neg.at(0, 0, 0) = -0.01f;
  const Environment rung(neg);
  EXPECT_EQ(rung.clamped_texels(), 2u);
  EXPECT_EQ(rung.texture().level(0).at(5, 2, 1), 0);
  Image nan = make_image(8, 4, 3);
  nan.at(1, 3, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(why(nan).find("non-finite texel at (1, 3)"), std::string::npos);
  EXPECT_NE(why(make_image(8, 4, 3), 0, -1).find("intensity"), std::string::npos);
  EXPECT_NE(why(make_image(8, 4, 3), std::nan(""), 1).find("rotation"), std::string::npos);
  const EnvironmentLoad missing = load_environment("/nonexistent/sky.exr");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("/nonexistent/sky.exr"), std::string::npos);
}

TEST(Environment, TheBlenderHdrisLoad) {
  const std::string path = "/usr/share/blender/datafiles/studiolights/world/courtyard.exr";
  if (!std::ifstream(path)) GTEST_SKIP() << "blender-data is not installed (scripts/install-deps)";
  const EnvironmentLoad e = load_environment(path);
  ASSERT_TRUE(e.ok()) << e.error;
  EXPECT_EQ(e.environment->texture().level(0).width, 2 * e.environment->texture().level(0).height);
  EXPECT_GT(e.environment->radiance(Vec3<double>(0, 1, 0)).maxCoeff(), 0);
  EXPECT_GT(e.environment->clamped_texels(), 0u);  // its DWA ringing, read as 0
}

}  // namespace
}  // namespace dgtex
