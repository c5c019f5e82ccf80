// Wavefront tracing (§12) against the arbiter: real ray bundles. An astigmatic incident
// wavefront (random symmetric Q in a random, non-principal frame, parametrized by a random
// non-orthogonal M) is intersected with the actual surface ray by ray (Newton), each ray is
// reflected or refracted by the vector laws at its own hit, and the outgoing bundle's position
// and direction derivatives are taken by Richardson central differences. Against that:
//  - Igehy's ray differentials (X_h, Dd after the event), and
//  - the curvature-tensor update (Q after transfer and the event), compared with
//    Q = −X₂⁻¹D₂ of the measured bundle, and the bundle it gives (reflect_by_wavefront,
//    refract_by_wavefront: the renderer's wavefront footprint model),
// for reflection, refraction into glass (μ = 1/1.5) and out of it (μ = 1.5), on a sphere,
// cylinder, torus, ellipsoid and bicubic patch, 1000 seeded cases each, incidence from normal
// to near-grazing (85°; 38° leaving glass, below total internal reflection). Double; tolerance
// 1e-6 relative (FD of traced rays at h = 2.5e-4 with one Richardson step).
#include <gtest/gtest.h>

#include <numbers>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "dgtex/wavefront/wavefront_tracing.hpp"
#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;

enum class Mode { reflect, refract_in, refract_out };
const char* name(Mode m) {
  return m == Mode::reflect ? "reflect" : m == Mode::refract_in ? "refract in" : "refract out";
}

auto ellipsoid() {
  return make_surface([](auto u, auto v) {
    using T = decltype(u);
    using std::cos, std::sin;
    const T phi = T(2 * kPi) * u, theta = T(kPi) * (v - T(0.5));
    return Vec3<T>(T(1.5) * cos(theta) * cos(phi), T(1.1) * cos(theta) * sin(phi),
                   T(0.7) * sin(theta));
  });
}

/// A unit vector at angle θ from `axis`, random azimuth.
Vec3<double> tilted(const Vec3<double>& axis, double theta, double azimuth) {
  const Vec3<double> a = axis.normalized();
  const Vec3<double> t =
      (std::abs(a(0)) < 0.9 ? Vec3<double>(1, 0, 0) : Vec3<double>(0, 1, 0)).cross(a).normalized();
  const Vec3<double> b = a.cross(t);
  return std::cos(theta) * a + std::sin(theta) * (std::cos(azimuth) * t + std::sin(azimuth) * b);
}

struct Case {
  RayDifferentials<double> incident;  ///< at the bundle's origin
  Wavefront<double> wavefront;        ///< the same bundle as a curvature tensor
  double distance;                    ///< origin → hit
  Vec3<double> uvt;                   ///< the central ray's hit (u, v, t)
};

/// An astigmatic incident bundle arriving at surface point (u, v) from the `side` of its normal.
template <class Surface>
Case incident_bundle(std::mt19937_64& g, const Surface& surface, double u, double v, double side,
                     double max_angle) {
  const Neighborhood<double> nb = neighborhood(surface, u, v);
  const double theta = test::uniform(g, 0, 1) < 0.05 ? 0.0 : test::uniform(g, 0, max_angle);
  const Vec3<double> d0 = -tilted(side * nb.normal, theta, test::uniform(g, 0, 2 * kPi));
  const double t = test::uniform(g, 0.5, 3);
  // Frame ⊥ d0 (random), symmetric Q, and a non-orthogonal parametrization M (rows ∂/∂i, ∂/∂j).
  const Vec3<double> e1 = tilted(d0, kPi / 2, test::uniform(g, 0, 2 * kPi));
  const Vec3<double> e2 = d0.cross(e1);
  Mat2<double> q;
  q << test::uniform(g, -1, 1), test::uniform(g, -1, 1), 0, test::uniform(g, -1, 1);
  q(1, 0) = q(0, 1);
  Mat2<double> m;
  m << test::uniform(g, 0.5, 1.5), test::uniform(g, -0.5, 0.5), test::uniform(g, -0.5, 0.5),
      test::uniform(g, 0.5, 1.5);
  m *= 0.05;
  Mat23<double> e;
  e << e1, e2;
  Case c;
  c.incident.origin = nb.position - t * d0;
  c.incident.direction = d0;
  c.incident.dorigin_dij = m * e;          // dx = [di dj]·M·E
  c.incident.ddirection_dij = -m * q * e;  // dn = −dx Q
  c.incident.status = Status::ok;
  c.wavefront.position = c.incident.origin;
  c.wavefront.direction = d0;
  c.wavefront.e1 = e1;
  c.wavefront.e2 = e2;
  c.wavefront.q = q;
  c.wavefront.status = Status::ok;
  c.distance = t;
  c.uvt = Vec3<double>(u, v, t);
  return c;
}

/// Traces the actual ray (i, j) of the bundle: hit, then the outgoing direction by the vector
/// laws with the exact normal there. nullopt on a miss or total internal reflection.
template <class Surface>
std::optional<std::pair<Vec3<double>, Vec3<double>>> trace(const Surface& surface, const Case& c,
                                                           Mode mode, double di, double dj) {
  Ray<double> ray;
  const Vec2<double> ij(di, dj);
  ray.origin = c.incident.origin + ij * c.incident.dorigin_dij;
  ray.direction = (c.incident.direction + ij * c.incident.ddirection_dij).normalized();
  ray.status = Status::ok;
  const auto hit = test::intersect(surface, ray, c.uvt);
  if (!hit) return std::nullopt;
  const Neighborhood<double> nb = neighborhood(surface, (*hit)(0), (*hit)(1));
  const Interface<double> s = facing_interface(nb, ray.direction);
  Vec3<double> out;
  if (mode == Mode::reflect) {
    out = reflect_direction(ray.direction, s.normal);
  } else {
    const auto r = mode == Mode::refract_in ? refract_direction(ray.direction, s.normal, 1.0, 1.5)
                                            : refract_direction(ray.direction, s.normal, 1.5, 1.0);
    if (!r.valid) return std::nullopt;
    out = r.direction;
  }
  return std::make_pair(nb.position, out);
}

template <class Surface>
void expect_bundles_match(const Surface& surface, double v_lo, double v_hi, unsigned seed) {
  for (Mode mode : {Mode::reflect, Mode::refract_in, Mode::refract_out}) {
    SCOPED_TRACE(name(mode));
    auto g = test::rng(seed);
    int done = 0;
    double worst_x = 0, worst_d = 0, worst_q = 0, worst_float = 0, worst_float_q = 0;
    for (int tries = 0; done < 1000 && tries < 5000; ++tries) {
      const double u = test::uniform(g, 0, 1), v = test::uniform(g, v_lo, v_hi);
      const double side = mode == Mode::refract_out ? -1 : 1;
      const double max_angle = (mode == Mode::refract_out ? 38.0 : 85.0) * kPi / 180;
      const Case c = incident_bundle(g, surface, u, v, side, max_angle);
      bool ok = true;
      auto pos = [&](double di, double dj) {
        const auto r = trace(surface, c, mode, di, dj);
        ok = ok && r.has_value();
        return r ? r->first : Vec3<double>(0, 0, 0);
      };
      auto dir = [&](double di, double dj) {
        const auto r = trace(surface, c, mode, di, dj);
        ok = ok && r.has_value();
        return r ? r->second : Vec3<double>(0, 0, 0);
      };
      Mat23<double> x_fd, d_fd;
      // h = 2.5e-4: strongly curved outgoing bundles (|κ| ~ 40 off the ellipsoid's tight end)
      // need the smaller step for the FD arbiter itself to reach 1e-7.
      const double h = 2.5e-4;
      x_fd << test::derivative([&](double t) { return pos(t, 0); }, h),
          test::derivative([&](double t) { return pos(0, t); }, h);
      d_fd << test::derivative([&](double t) { return dir(t, 0); }, h),
          test::derivative([&](double t) { return dir(0, t); }, h);
      if (!ok) continue;  // a bundle ray missed (near a silhouette) or reflected totally
      // Igehy's ray differentials.
      const RayDifferentials<double> at = advance(c.incident, c.distance);
      const Neighborhood<double> nb = neighborhood(surface, u, v);
      const Interface<double> s = facing_interface(nb, at.direction);
      const RayDifferentials<double> out = mode == Mode::reflect      ? reflect(at, s)
                                           : mode == Mode::refract_in ? refract(at, s, 1.0, 1.5)
                                                                      : refract(at, s, 1.5, 1.0);
      ASSERT_TRUE(out.valid()) << to_string(out.status);
      const double ex = (out.dorigin_dij - x_fd).norm() / x_fd.norm();
      const double ed = (out.ddirection_dij - d_fd).norm() / std::max(d_fd.norm(), 1e-3);
      // The curvature tensor, transferred then updated, against the measured bundle's.
      const Wavefront<double> w0 = transfer(c.wavefront, c.distance);
      if (!w0.valid()) continue;  // the incident bundle focuses before the surface
      const Wavefront<double> w = mode == Mode::reflect      ? reflect(w0, s)
                                  : mode == Mode::refract_in ? refract(w0, s, 1.0, 1.5)
                                                             : refract(w0, s, 1.5, 1.0);
      ASSERT_TRUE(w.valid()) << to_string(w.status);
      Mat23<double> e;
      e << w.e1, w.e2;
      const Mat2<double> q_fd = -(x_fd * e.transpose()).inverse() * (d_fd * e.transpose());
      const double eq = (w.q - q_fd).norm() / std::max(q_fd.norm(), 1.0);
      worst_x = std::max(worst_x, ex), worst_d = std::max(worst_d, ed);
      worst_q = std::max(worst_q, eq);
      ASSERT_LE(ex, 1e-6) << "X after the event";
      ASSERT_LE(ed, 1e-6) << "Dd after the event";
      // The bundle through the curvature-tensor law (the renderer's --footprint wavefront):
      // the same ray, the same X_h, and Dd against the arbiter and against Igehy's.
      const RayDifferentials<double> by_q = mode == Mode::reflect ? reflect_by_wavefront(at, s)
                                            : mode == Mode::refract_in
                                                ? refract_by_wavefront(at, s, 1.0, 1.5)
                                                : refract_by_wavefront(at, s, 1.5, 1.0);
      ASSERT_TRUE(by_q.valid()) << to_string(by_q.status);
      ASSERT_EQ(by_q.origin, out.origin);
      ASSERT_EQ(by_q.direction, out.direction);
      ASSERT_EQ(by_q.dorigin_dij, out.dorigin_dij);
      ASSERT_LE((by_q.ddirection_dij - d_fd).norm() / std::max(d_fd.norm(), 1e-3), 1e-6)
          << "Dd by the curvature tensor";
      ASSERT_LE((by_q.ddirection_dij - out.ddirection_dij).norm() /
                    std::max(out.ddirection_dij.norm(), 1e-3),
                1e-9)
          << "the two laws";
      ASSERT_LE(eq, 1e-6) << "Q after the event\n" << w.q << "\nvs\n" << q_fd;
      // The two representations agree: Q from Igehy's differentials in the tensor's frame.
      const Mat2<double> q_rd =
          -(out.dorigin_dij * e.transpose()).inverse() * (out.ddirection_dij * e.transpose());
      ASSERT_LE((w.q - q_rd).norm() / std::max(q_rd.norm(), 1.0), 1e-9);
      ASSERT_LT((w.e1.cross(w.e2) - w.direction).norm(), 1e-12);  // right-handed frame
      // The same event in float (the float instantiation of the whole chain: neighbourhood,
      // interface, Igehy's update) against the double arbiter.
      const RayDifferentials<float> at_f = at.cast<float>();
      const Neighborhood<float> nb_f = neighborhood_from_derivatives(
          surface.derivatives(u, v).template cast<float>(), Vec2<float>(float(u), float(v)));
      const Interface<float> s_f = facing_interface(nb_f, at_f.direction);
      const RayDifferentials<float> out_f = mode == Mode::reflect ? reflect(at_f, s_f)
                                            : mode == Mode::refract_in
                                                ? refract(at_f, s_f, 1.0f, 1.5f)
                                                : refract(at_f, s_f, 1.5f, 1.0f);
      ASSERT_TRUE(out_f.valid()) << to_string(out_f.status);
      const RayDifferentials<float> by_q_f = mode == Mode::reflect ? reflect_by_wavefront(at_f, s_f)
                                             : mode == Mode::refract_in
                                                 ? refract_by_wavefront(at_f, s_f, 1.0f, 1.5f)
                                                 : refract_by_wavefront(at_f, s_f, 1.5f, 1.0f);
      ASSERT_TRUE(by_q_f.valid()) << to_string(by_q_f.status);
      worst_float_q = std::max(worst_float_q, (by_q_f.ddirection_dij.cast<double>() - d_fd).norm() /
                                                  std::max(d_fd.norm(), 1e-3));
      worst_float = std::max(
          {worst_float, (out_f.dorigin_dij.cast<double>() - x_fd).norm() / x_fd.norm(),
           (out_f.ddirection_dij.cast<double>() - d_fd).norm() / std::max(d_fd.norm(), 1e-3)});
      ++done;
    }
    EXPECT_EQ(done, 1000);
    EXPECT_LE(worst_float, 1e-4) << "float events";  // float rounding through one event
    // Through Q = −X₂⁻¹D₂ (an inverse more than Igehy's update) float rounds a little more.
    EXPECT_LE(worst_float_q, 3e-4) << "float events by the curvature tensor";
    std::printf("%s: float Dd error, Igehy %.2e, curvature tensor %.2e\n", name(mode), worst_float,
                worst_float_q);
    ::testing::Test::RecordProperty(std::string("worst_q_") + name(mode), std::to_string(worst_q));
    ::testing::Test::RecordProperty(std::string("worst_float_") + name(mode),
                                    std::to_string(worst_float));
    (void)worst_x, (void)worst_d;
  }
}

TEST(WavefrontTracing, SphereBundles) {
  expect_bundles_match(Sphere<double>{1.2}, 0.05, 0.95, 301);
}
TEST(WavefrontTracing, CylinderBundles) {
  expect_bundles_match(Cylinder<double>{0.8, 2}, 0.1, 0.9, 302);
}
TEST(WavefrontTracing, TorusBundles) {
  expect_bundles_match(Torus<double>{2, 0.7}, 0, 1, 303);
}
TEST(WavefrontTracing, EllipsoidBundles) {
  expect_bundles_match(ellipsoid(), 0.05, 0.95, 304);
}
TEST(WavefrontTracing, BezierPatchBundles) {
  expect_bundles_match(BezierPatch<double>::example(), 0.05, 0.95, 305);
}

TEST(WavefrontTracing, FrameStaysOrthonormalNearNormalIncidence) {
  // |d × n| from 1e-3 down to 100ε: the common axis u′ = (d × n)/|d × n| is then far from
  // exact, and the outgoing frame must still be orthonormal, right-handed and ⊥ the new
  // direction to rounding (and the event must not fail: it is not edge-on).
  Interface<double> s;
  s.position = Vec3<double>(0, 0, 0);
  s.normal = Vec3<double>(0.36, 0.48, 0.8);                             // unit
  s.dndx = Mat3<double>::Identity() - s.normal.transpose() * s.normal;  // a unit sphere's W
  s.status = Status::ok;
  const Vec3<double> t = Vec3<double>(0.8, -0.6, 0).normalized();  // ⊥ n
  for (double tilt : {1e-3, 1e-6, 1e-9, 1e-12, 100 * std::numeric_limits<double>::epsilon()}) {
    SCOPED_TRACE(tilt);
    Wavefront<double> w;
    w.direction = (-s.normal + tilt * t).normalized();
    w.e1 = w.direction.cross(Vec3<double>(0, 0, 1)).normalized();
    w.e2 = w.direction.cross(w.e1);
    w.q << 0.3, 0.1, 0.1, -0.2;
    w.status = Status::ok;
    for (const Wavefront<double>& out : {reflect(w, s), refract(w, s, 1.0, 1.5)}) {
      ASSERT_TRUE(out.valid()) << to_string(out.status);
      EXPECT_NEAR(out.e1.norm(), 1, 1e-15);
      EXPECT_NEAR(out.e2.norm(), 1, 1e-15);
      EXPECT_LT(std::abs(out.e1.dot(out.direction)), 1e-15);
      EXPECT_LT(std::abs(out.e2.dot(out.direction)), 1e-15);
      EXPECT_LT(std::abs(out.e1.dot(out.e2)), 1e-15);
      EXPECT_LT((out.e1.cross(out.e2) - out.direction).norm(), 1e-15);
    }
  }
}

}  // namespace
}  // namespace dgtex
