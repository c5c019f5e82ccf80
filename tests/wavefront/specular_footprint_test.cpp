// Specular footprints (§12.1) through 1–3 events against the arbiter: (u, v) on the textured
// surface obtained by tracing actual rays through neighbouring pixels (exact sphere
// intersections, vector reflection/refraction laws), differenced with Richardson central
// differences. Scene: a unit sphere at the origin — a mirror, or glass (η = 1.5) — inside a
// textured environment sphere of radius 10 (its own (u, v)). Paths: mirror (1 event), glass in
// and out (2), glass in, internal reflection, out (3). 1000 seeded views each, in double and
// in float (the arbiter in double); tolerance relative to |J|: 1e-6 (double), 2e-3 (float).
#include <gtest/gtest.h>

#include <numbers>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/wavefront/interface.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "dgtex/wavefront/specular_footprint.hpp"
#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGlass = 1.5, kEnv = 10;

using Kind = SpecularEvent<double>::Kind;

/// (u, v) of a point on the built-in sphere's parametrization (longitude, latitude).
Vec2<double> sphere_uv(const Vec3<double>& p) {
  double u = std::atan2(p(1), p(0)) / (2 * kPi);
  if (u < 0) u += 1;
  return Vec2<double>(u, std::asin(std::clamp(p(2) / p.norm(), -1.0, 1.0)) / kPi + 0.5);
}

/// The next intersection of a ray with the origin-centred sphere of radius r: the nearest
/// root beyond a small epsilon (so a ray leaving the surface does not re-hit its origin).
std::optional<double> hit_sphere(const Vec3<double>& o, const Vec3<double>& d, double r) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r, disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double s = std::sqrt(disc);
  for (double t : {-b - s, -b + s})
    if (t > 1e-9) return t;
  return std::nullopt;
}

struct Path {
  std::vector<SpecularEvent<double>> events;
  Neighborhood<double> target;
  double min_cos = 1;  ///< the most grazing incidence along the path
};

/// The neighbourhood of `surface` in S at the double neighbourhood's (u, v), placed at its
/// (exact) position.
template <class S, class Surface>
Neighborhood<S> in_precision(const Surface& surface, const Neighborhood<double>& nb) {
  Neighborhood<S> out = neighborhood(surface, S(nb.uv(0)), S(nb.uv(1)));
  out.position = nb.position.cast<S>();
  return out;
}

/// specular_footprint() in S for a path traced in double.
template <class S>
TextureJacobian<S> footprint_in(const RayDifferentials<double>& r, const Path& p) {
  std::vector<SpecularEvent<S>> events;
  for (const SpecularEvent<double>& e : p.events) {
    SpecularEvent<S> f;
    f.hit = in_precision<S>(Sphere<S>{1}, e.hit);
    f.kind = e.kind == Kind::reflection ? SpecularEvent<S>::Kind::reflection
                                        : SpecularEvent<S>::Kind::refraction;
    f.eta_i = S(e.eta_i);
    f.eta_t = S(e.eta_t);
    events.push_back(f);
  }
  return specular_footprint<S>(r.template cast<S>(), std::span(events),
                               in_precision<S>(Sphere<S>{S(kEnv)}, p.target));
}

/// Traces the actual ray through the scene with the event kinds of `kinds`; nullopt if the
/// path changes (a miss, or total internal reflection where refraction was expected).
std::optional<Path> trace(Vec3<double> o, Vec3<double> d, const std::vector<Kind>& kinds) {
  Path p;
  bool inside = false;
  const Sphere<double> unit{1}, env{kEnv};
  for (Kind k : kinds) {
    const auto t = hit_sphere(o, d, 1);
    if (!t) return std::nullopt;
    o = o + *t * d;
    const Vec2<double> uv = sphere_uv(o);
    SpecularEvent<double> e;
    e.hit = neighborhood(unit, uv(0), uv(1));
    e.hit.position = o;  // exact on the ray (the parametrization round trip is not)
    e.kind = k;
    const Interface<double> s = facing_interface(e.hit, d);
    p.min_cos = std::min(p.min_cos, std::abs(d.dot(s.normal)));
    if (k == Kind::reflection) {
      d = reflect_direction(d, s.normal);
    } else {
      e.eta_i = inside ? kGlass : 1.0;
      e.eta_t = inside ? 1.0 : kGlass;
      const auto r = refract_direction(d, s.normal, e.eta_i, e.eta_t);
      if (!r.valid) return std::nullopt;
      d = r.direction;
      inside = !inside;
    }
    p.events.push_back(e);
  }
  const auto t = hit_sphere(o, d, kEnv);
  if (!t) return std::nullopt;
  const Vec3<double> x = o + *t * d;
  const Vec2<double> uv = sphere_uv(x);
  p.target = neighborhood(env, uv(0), uv(1));
  p.target.position = x;
  return p;
}

template <class S>
void expect_footprints_match(const std::vector<Kind>& kinds, unsigned seed) {
  const double tol = test::tolerance<S>(1e-6, 2e-3);
  auto g = test::rng(seed);
  int done = 0;
  for (int tries = 0; done < 1000 && tries < 20000; ++tries) {
    // A camera 3–6 from the origin looking near the sphere.
    const Vec3<double> dir = test::uniform_vector<3>(g, -1, 1);
    if (dir.norm() < 0.2 || dir.norm() > 1) continue;
    const Vec3<double> eye = test::uniform(g, 3, 6) * dir.normalized();
    const Vec3<double> target = test::uniform_vector<3>(g, -0.5, 0.5);
    const auto view = look_at_view<double>(eye, target, Vec3<double>(0.1, 0.2, 1));
    if (!view) continue;
    const Camera<double> cam = make_camera<double>(Mat4<double>::Identity(), *view,
                                                   perspective_projection<double>(0.8, 1, 0.1, 100),
                                                   screen_map<double>(400, 400), 400, 400);
    const Vec2<double> ij = test::uniform_vector<2>(g, 100, 300);
    const RayDifferentials<double> r = camera_ray_differentials(cam, ij);
    const auto central = trace(r.origin, r.direction, kinds);
    if (!central) continue;
    // Stay clear of grazing hits, the target's seam and poles, where FD over pixels breaks.
    const Vec2<double> tuv = central->target.uv;
    if (central->min_cos < 0.15 || std::abs(tuv(0) - 0.5) > 0.4 || std::abs(tuv(1) - 0.5) > 0.35)
      continue;
    bool ok = true;
    auto uv = [&](double di, double dj) {
      const Ray<double> ray = ray_from_screen(cam, Vec2<double>(ij(0) + di, ij(1) + dj));
      const auto p = trace(ray.origin, ray.direction, kinds);
      ok = ok && p.has_value();
      return p ? p->target.uv : Vec2<double>(0, 0);
    };
    Mat2<double> fd;
    fd << test::derivative([&](double t) { return uv(t, 0); }, 1e-3),
        test::derivative([&](double t) { return uv(0, t); }, 1e-3);
    if (!ok) continue;
    const TextureJacobian<S> j = footprint_in<S>(r, *central);
    ASSERT_TRUE(j.valid()) << to_string(j.status);
    ASSERT_LE((j.duv_dij.template cast<double>() - fd).norm() / fd.norm(), tol)
        << j.duv_dij << "\nvs\n"
        << fd;
    ++done;
  }
  EXPECT_EQ(done, 1000);
}

template <class S>
class SpecularFootprintTest : public ::testing::Test {};
TYPED_TEST_SUITE(SpecularFootprintTest, test::Scalars);

TYPED_TEST(SpecularFootprintTest, MirrorSphereOneBounce) {
  expect_footprints_match<TypeParam>({Kind::reflection}, 401);
}

TYPED_TEST(SpecularFootprintTest, GlassSphereInAndOut) {
  expect_footprints_match<TypeParam>({Kind::refraction, Kind::refraction}, 402);
}

TYPED_TEST(SpecularFootprintTest, GlassSphereWithAnInternalReflection) {
  expect_footprints_match<TypeParam>({Kind::refraction, Kind::reflection, Kind::refraction}, 403);
}

TEST(SpecularFootprint, FailuresSayWhere) {
  RayDifferentials<double> r;
  r.origin = Vec3<double>(0, 0, 5);
  r.direction = Vec3<double>(0, 0, -1);
  r.dorigin_dij << 0.01, 0, 0, 0, 0.01, 0;
  r.status = Status::ok;
  const Neighborhood<double> target = neighborhood(Sphere<double>{kEnv}, 0.5, 0.25);
  // An event whose neighbourhood is invalid (a pole) passes its reason on.
  SpecularEvent<double> pole;
  pole.hit = neighborhood(Sphere<double>{1}, 0.3, 1.0);
  EXPECT_EQ(specular_footprint<double>(r, std::span(&pole, 1), target).status,
            Status::degenerate_tangents);
  // Total internal reflection leaving glass at a steep angle.
  SpecularEvent<double> exit;
  exit.hit = neighborhood(Sphere<double>{1}, 0.0, 0.5);  // (1, 0, 0), normal +x
  exit.hit.position = Vec3<double>(1, 0, 0);
  exit.kind = Kind::refraction;
  exit.eta_i = kGlass;
  exit.eta_t = 1;
  RayDifferentials<double> inside = r;
  inside.origin = Vec3<double>(0.2, -1, 0);
  inside.direction = Vec3<double>(0.8, 1, 0).normalized();  // ~51° from the normal: > 41.8°
  EXPECT_EQ(specular_footprint<double>(inside, std::span(&exit, 1), target).status,
            Status::total_internal_reflection);
}

TEST(SpecularFootprint, AHitBehindTheRayIsBehindTheEye) {
  // The mirror is behind the ray's origin: advancing to it by a negative t would flip J's sign;
  // the traced route says behind_eye, as the direct route (jacobian_at_hit) does.
  RayDifferentials<double> r;
  r.origin = Vec3<double>(0, 0, 5);
  r.direction = Vec3<double>(0, 0, 1);  // away from the sphere
  r.dorigin_dij << 0.01, 0, 0, 0, 0.01, 0;
  r.status = Status::ok;
  SpecularEvent<double> mirror;
  mirror.hit = neighborhood(Sphere<double>{1}, 0.25, 0.75);
  const Neighborhood<double> target = neighborhood(Sphere<double>{kEnv}, 0.5, 0.25);
  EXPECT_EQ(trace_specular<double>(r, std::span(&mirror, 1)).status, Status::behind_eye);
  EXPECT_EQ(specular_footprint<double>(r, std::span(&mirror, 1), target).status,
            Status::behind_eye);
  // Refraction indices that are not positive numbers are a parameter error, not total
  // internal reflection.
  r.direction = Vec3<double>(0, 0, -1);
  const Interface<double> s =
      facing_interface(neighborhood(Sphere<double>{1}, 0.3, 0.9), r.direction);
  for (const double eta : {0.0, -1.5, std::nan("")})
    EXPECT_EQ(refract(r, s, 1.0, eta).status, Status::invalid_parameter) << eta;
}

}  // namespace
}  // namespace dgtex
