// The batched per-pixel footprints, pixel_footprints(): its Jacobian against the arbiter —
// central differences of (u, v) ray-cast through neighbouring pixels — and every field
// against the one-pixel reference chain reference_pixel_footprint() (as is the one-pixel
// pixel_footprint()), on a sphere, a torus and a Bézier
// patch, under perspective, orthographic and oblique cameras at seeded random poses, float
// and double; then every kind of bad pixel, which must come out with the reference's status.
#include "dgtex/footprint/pixel_footprints.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "footprint/ray_cast.hpp"
#include "support/simd_levels.hpp"

namespace dgtex {
namespace {

using test::CameraKind;
using test::kKinds;

template <class S>
class PixelFootprintsTest : public ::testing::Test {
 protected:
  // Against the ray-cast arbiter (relative, Frobenius): float carries the camera's and the
  // surface's float rounding; double is limited by the arbiter's own Richardson error.
  const double fd_tol = std::is_same_v<S, float> ? 2e-3 : 1e-6;
  // Against the reference chain: the same quantities in a different order.
  const double ref_tol = std::is_same_v<S, float> ? 2e-4 : 1e-10;
};
TYPED_TEST_SUITE(PixelFootprintsTest, test::Scalars);

double relative(const Mat2<double>& a, const Mat2<double>& ref) {
  return (a - ref).norm() / ref.norm();
}

/// Every field of two pixel footprints, bit for bit.
template <class S>
bool same_footprint(const PixelFootprint<S>& a, const PixelFootprint<S>& b) {
  return a.footprint.status == b.footprint.status &&
         test::same_coefficients(a.footprint.duv_dij, b.footprint.duv_dij) &&
         test::same_bits(a.ellipse.major_diameter, b.ellipse.major_diameter) &&
         test::same_bits(a.ellipse.minor_diameter, b.ellipse.minor_diameter) &&
         test::same_coefficients(a.ellipse.major_axis, b.ellipse.major_axis) &&
         test::same_coefficients(a.ellipse.minor_axis, b.ellipse.minor_axis);
}

/// The batch under every SIMD level this CPU has (dgtex/math/simd_level.hpp), footprints and
/// neighbourhoods: the AVX2 instance of the lanes must equal the baseline bit for bit.
template <class S, class Surface>
void expect_same_under_every_simd_level(const CameraRays<S>& rays, const Surface& surface,
                                        const std::vector<PixelHit<S>>& hits) {
  std::vector<std::vector<PixelFootprint<S>>> fp;
  std::vector<std::vector<Neighborhood<S>>> nb;
  test::for_each_simd_level([&](SimdLevel) {
    fp.emplace_back(hits.size());
    nb.emplace_back(hits.size());
    // (From the one-point derivatives: see test::OnePointAtATime.)
    test::with_level_independent_derivatives(surface, [&](const auto& s) {
      pixel_footprints(rays, s, hits, std::span(fp.back()), std::span(nb.back()));
    });
  });
  for (std::size_t l = 1; l < fp.size(); ++l)
    for (std::size_t k = 0; k < hits.size(); ++k) {
      ASSERT_TRUE(same_footprint(fp[l][k], fp[0][k])) << "pixel " << k;
      ASSERT_TRUE(test::same_neighborhood(nb[l][k], nb[0][k])) << "pixel " << k;
    }
}

/// 60 cameras per kind, each looking at a random surface point; per camera 37 pixels — that
/// point's and 36 around it, up to ±40 px away, ray-cast onto the surface — so that blocks
/// are full (two of 16 floats, four of 8 doubles, when every ray hits) and mixed. The centre pixel
/// is checked against the ray-cast arbiter, every pixel against the reference chain.
template <class S, class SurfaceS, class SurfaceD>
void expect_batch_matches(const SurfaceS& surface_s, const SurfaceD& surface, double v_lo,
                          double v_hi, double fd_tol, double base_ref_tol, unsigned seed) {
  for (CameraKind kind : kKinds) {
    SCOPED_TRACE(test::name(kind));
    auto g = test::rng(seed);
    int cameras = 0, checked_fd = 0, checked_ref = 0;
    for (int tries = 0; cameras < 60 && tries < 3000; ++tries) {
      const auto view = test::random_view(g, surface, kind, v_lo, v_hi);
      if (!view) continue;
      ++cameras;
      const Camera<double>& cam = view->camera;
      const Vec2<double> uv = view->nb.uv;
      const Vec3<double> uvt(uv(0), uv(1), view->t);
      std::vector<PixelHit<S>> hits{{view->ij.template cast<S>(), uv.template cast<S>()}};
      for (int k = 0; k < 36; ++k) {
        const Vec2<double> ij = view->ij + test::uniform_vector<2>(g, -40, 40);
        const auto hit = test::cast(cam, surface, ij, uvt);
        if (hit && (*hit)(1) >= v_lo && (*hit)(1) <= v_hi)
          hits.push_back({ij.template cast<S>(), Vec2<S>(S((*hit)(0)), S((*hit)(1)))});
      }
      const CameraRays<S> rays = camera_rays(
          make_camera<S>(cam.screen_from_world.template cast<S>(), test::kWidth, test::kHeight));
      ASSERT_TRUE(rays.valid());
      ASSERT_EQ(rays.ray_case,
                kind == CameraKind::perspective ? RayCase::perspective : RayCase::parallel);
      std::vector<PixelFootprint<S>> out(hits.size());
      pixel_footprints(rays, surface_s, hits, std::span(out));
      expect_same_under_every_simd_level(rays, surface_s, hits);
      // With the neighbourhoods too: the same footprints, and neighborhoods() of the same (u, v)
      // (one derivative evaluation serves both, so both are equal exactly).
      {
        std::vector<PixelFootprint<S>> both(hits.size());
        std::vector<Neighborhood<S>> nb(hits.size()), nb_ref(hits.size());
        pixel_footprints(rays, surface_s, hits, std::span(both), std::span(nb));
        std::vector<Vec2<S>> uvs;
        for (const PixelHit<S>& h : hits)
          uvs.push_back(h.uv);
        neighborhoods(surface_s, std::span<const Vec2<S>>(uvs), std::span(nb_ref));
        for (std::size_t k = 0; k < hits.size(); ++k) {
          ASSERT_EQ(both[k].footprint.status, out[k].footprint.status);
          ASSERT_TRUE(both[k].footprint.duv_dij == out[k].footprint.duv_dij);
          ASSERT_EQ(both[k].ellipse.major_diameter, out[k].ellipse.major_diameter);
          ASSERT_EQ(both[k].ellipse.minor_diameter, out[k].ellipse.minor_diameter);
          ASSERT_EQ(nb[k].status, nb_ref[k].status);
          ASSERT_TRUE(nb[k].position == nb_ref[k].position);
          ASSERT_TRUE(nb[k].normal == nb_ref[k].normal);
          ASSERT_TRUE(nb[k].curvature == nb_ref[k].curvature);
          ASSERT_EQ(nb[k].kappa1, nb_ref[k].kappa1);
          ASSERT_TRUE(nb[k].direction1 == nb_ref[k].direction1);
        }
      }
      // The arbiter, at the camera's own point.
      ASSERT_TRUE(out[0].valid()) << to_string(out[0].footprint.status);
      const double e = relative(out[0].footprint.duv_dij.template cast<double>(), view->jfd);
      ASSERT_LE(e, fd_tol) << "ij " << view->ij << "\n"
                           << out[0].footprint.duv_dij << "\nvs\n"
                           << view->jfd;
      ++checked_fd;
      // The reference chain, everywhere.
      for (std::size_t k = 0; k < hits.size(); ++k) {
        SCOPED_TRACE(testing::Message() << "pixel " << k << " ij " << hits[k].ij);
        const SurfaceDerivatives<S> dk = surface_s.derivatives(hits[k].uv(0), hits[k].uv(1));
        const PixelFootprint<S> ref = reference_pixel_footprint(rays, dk, hits[k].ij);
        // The one-pixel call (the batch's arithmetic with one lane) against the reference too,
        // from the same one-point derivatives.
        const PixelFootprint<S> one = pixel_footprint(rays, dk, hits[k].ij);
        ASSERT_EQ(one.footprint.status, ref.footprint.status);
        ASSERT_EQ(out[k].footprint.status, ref.footprint.status);
        if (!ref.valid()) continue;
        ++checked_ref;
        const Mat2<double> jr = ref.footprint.duv_dij.template cast<double>();
        // Both are rounded computations of the same J, whose conditioning is 1/|cos| of the
        // angle between ray and normal: near grazing, float rounding is amplified as much.
        const Vec3<double> x = dk.position.template cast<double>();
        const Vec3<double> n = dk.dpdu.cross(dk.dpdv).template cast<double>().normalized();
        const Vec3<double> d =
            (rays.ray_case == RayCase::perspective ? (x - rays.eye.template cast<double>()).eval()
                                                   : rays.direction0.template cast<double>().eval())
                .normalized();
        const double ref_tol = base_ref_tol / std::max(std::abs(d.dot(n)), 1e-3);
        EXPECT_LE(relative(out[k].footprint.duv_dij.template cast<double>(), jr), ref_tol);
        EXPECT_LE(relative(one.footprint.duv_dij.template cast<double>(), jr), ref_tol);
        EXPECT_NEAR(one.ellipse.major_diameter, ref.ellipse.major_diameter,
                    ref_tol * double(ref.ellipse.major_diameter));
        EXPECT_NEAR(one.ellipse.minor_diameter, ref.ellipse.minor_diameter,
                    ref_tol * double(ref.ellipse.major_diameter));
        const Ellipse<S>& a = out[k].ellipse;
        const Ellipse<S>& b = ref.ellipse;
        const double s1 = double(b.major_diameter);
        EXPECT_NEAR(a.major_diameter, b.major_diameter, ref_tol * s1);
        EXPECT_NEAR(a.minor_diameter, b.minor_diameter, ref_tol * s1);
        if (b.major_diameter - b.minor_diameter > 1e-2 * b.major_diameter) {  // axes defined
          EXPECT_LE((a.major_axis - b.major_axis).norm(), 100 * ref_tol);
          EXPECT_LE((a.minor_axis - b.minor_axis).norm(), 100 * ref_tol);
        }
      }
    }
    EXPECT_EQ(cameras, 60);
    EXPECT_GE(checked_ref, 300);
    ::testing::Test::RecordProperty(std::string("checked_") + test::name(kind),
                                    std::to_string(checked_fd + checked_ref));
  }
}

TYPED_TEST(PixelFootprintsTest, SphereMatchesRayCastAndTheReferenceChain) {
  using S = TypeParam;
  expect_batch_matches<S>(Sphere<S>{S(1.5)}, Sphere<double>{1.5}, 0.05, 0.95, this->fd_tol,
                          this->ref_tol, 301);
}

TYPED_TEST(PixelFootprintsTest, TorusMatchesRayCastAndTheReferenceChain) {
  using S = TypeParam;
  expect_batch_matches<S>(Torus<S>{S(2), S(0.7)}, Torus<double>{2, 0.7}, 0, 1, this->fd_tol,
                          this->ref_tol, 302);
}

TYPED_TEST(PixelFootprintsTest, BezierPatchMatchesRayCastAndTheReferenceChain) {
  using S = TypeParam;  // no block derivatives: through the per-point fallback
  expect_batch_matches<S>(BezierPatch<S>::example(), BezierPatch<double>::example(), 0, 1,
                          this->fd_tol, this->ref_tol, 303);
}

/// A 4-unit-away pinhole looking down −z at the origin, 64² pixels.
template <class S>
Camera<S> overhead() {
  const auto view = look_at_view<S>(Vec3<S>(0, 0, 4), Vec3<S>(0, 0, 0), Vec3<S>(0, 1, 0));
  return make_camera<S>(Mat4<S>::Identity(), *view,
                        perspective_projection<S>(S(0.8), 1, S(0.1), 100), screen_map<S>(64, 64),
                        64, 64);
}

TYPED_TEST(PixelFootprintsTest, BadPixelsGetTheReferenceStatusAndNoNaN) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const CameraRays<S> rays = camera_rays(overhead<S>());
  ASSERT_TRUE(rays.valid());
  // A cone below the eye, apex (v = 1) at z = 2: x_u vanishes there exactly. (A sphere's
  // pole is no such case for a footprint: x_u is tiny but not zero in floating point, and the
  // Jacobian is then huge and correct — u changes wildly across a pixel there.)
  const Cone<S> cone{1, 2};
  const Vec2<S> centre(32, 32);
  struct Case {
    PixelHit<S> hit;
    Status expected;
  };
  const std::vector<Case> cases = {
      {{centre, Vec2<S>(0.3, 0.5)}, Status::ok},
      {{centre, Vec2<S>(0.3, 1.0)}, Status::degenerate_tangents},  // the apex
      {{centre, Vec2<S>(nan, 0.5)}, Status::non_finite_input},
      {{centre, Vec2<S>(0.3, inf)}, Status::non_finite_input},
      {{Vec2<S>(nan, 32), Vec2<S>(0.3, 0.5)}, Status::non_finite_input},
      {{Vec2<S>(inf, 32), Vec2<S>(0.3, 0.5)}, Status::non_finite_input},
  };
  std::vector<PixelHit<S>> hits;
  for (const Case& c : cases)
    hits.push_back(c.hit);
  std::vector<PixelFootprint<S>> out(hits.size());
  pixel_footprints(rays, cone, hits, std::span(out));
  expect_same_under_every_simd_level(rays, cone, hits);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "case " << k);
    EXPECT_EQ(out[k].footprint.status, cases[k].expected) << to_string(out[k].footprint.status);
    EXPECT_TRUE(out[k].footprint.duv_dij.allFinite());
    EXPECT_TRUE(std::isfinite(out[k].ellipse.major_diameter));
    if (!out[k].valid()) {
      EXPECT_EQ(out[k].footprint.duv_dij, Mat2<S>::Zero());
      EXPECT_EQ(out[k].ellipse.major_diameter, S(0));
    }
    // and the one-pixel call says the same
    const PixelFootprint<S> one = pixel_footprint(
        rays, cone.derivatives(cases[k].hit.uv(0), cases[k].hit.uv(1)), cases[k].hit.ij);
    EXPECT_EQ(one.footprint.status, cases[k].expected);
    EXPECT_TRUE(one.footprint.duv_dij.allFinite());
  }
}

TYPED_TEST(PixelFootprintsTest, HugeAndTinyFootprintsKeepFiniteAxes) {
  // A plane z = −D under a pinhole at the origin looking down, its (u, v) edges 2 and 1 long
  // and turned 30° (u, v ⊥ each other): one pixel spans w = D·2 tan(0.4)/64 world units, so
  // the footprint has σ₁ = w along v and σ₂ = w/2 along u. At D = 10²² its squares overflow
  // float: the fast path hands such pixels to the reference, whose ellipse scales J before
  // squaring it (unscaled, JᵀJ was infinite and the axes fell back to (1, 0): wrong).
  // (Tiny footprints cannot be made this way: a hit closer to the eye than the rounding of
  // the eye's own position, ~ε, has no meaningful footprint in either path.)
  using S = TypeParam;
  const auto view = look_at_view<S>(Vec3<S>(0, 0, 0), Vec3<S>(0, 0, -1), Vec3<S>(0, 1, 0));
  const CameraRays<S> rays = camera_rays(
      make_camera<S>(Mat4<S>::Identity(), *view, perspective_projection<S>(S(0.8), 1, S(0.1), 100),
                     screen_map<S>(64, 64), 64, 64));
  const S c = std::sqrt(S(3)) / 2, s = S(0.5);
  for (const double depth : {1e-3, 1.0, 1e10, 1e22}) {
    SCOPED_TRACE(testing::Message() << "depth " << depth);
    const Plane<S> plane{Vec3<S>(-1, -1, S(-depth)), Vec3<S>(2 * c, 2 * s, 0), Vec3<S>(-s, c, 0)};
    std::vector<PixelHit<S>> hits(9, {Vec2<S>(32, 32), Vec2<S>(0.5, 0.5)});
    std::vector<PixelFootprint<S>> out(hits.size());
    pixel_footprints(rays, plane, hits, std::span(out));
    const double w = depth * 2 * std::tan(0.4) / 64;
    for (const auto& p : out) {
      ASSERT_TRUE(p.valid()) << to_string(p.footprint.status);
      EXPECT_NEAR(p.ellipse.major_diameter / w, 1, 1e-3);
      EXPECT_NEAR(p.ellipse.minor_diameter / w, 0.5, 1e-3);
      EXPECT_NEAR(std::abs(p.ellipse.major_axis(1)), 1, 1e-4) << p.ellipse.major_axis;
      EXPECT_NEAR(std::abs(p.ellipse.minor_axis(0)), 1, 1e-4) << p.ellipse.minor_axis;
    }
  }
}

TYPED_TEST(PixelFootprintsTest, BehindTheEyeAndGrazingAreFlagged) {
  using S = TypeParam;
  const CameraRays<S> rays = camera_rays(overhead<S>());
  // A plane z = 8 is behind the eye at z = 4 looking down; the plane x = 0 contains the ray
  // through the image's central column (edge-on).
  const Plane<S> behind{Vec3<S>(-1, -1, 8), Vec3<S>(2, 0, 0), Vec3<S>(0, 2, 0)};
  const Plane<S> edge_on{Vec3<S>(0, -1, -1), Vec3<S>(0, 2, 0), Vec3<S>(0, 0, 2)};
  std::vector<PixelHit<S>> hits = {{Vec2<S>(32, 32), Vec2<S>(0.5, 0.5)}};
  std::vector<PixelFootprint<S>> out(1);
  pixel_footprints(rays, behind, hits, std::span(out));
  EXPECT_EQ(out[0].footprint.status, Status::behind_eye);
  hits[0] = {Vec2<S>(32, 20), Vec2<S>(0.5, 0.5)};  // the point (0, 0, 0) lies on plane x = 0
  pixel_footprints(rays, edge_on, hits, std::span(out));
  EXPECT_EQ(out[0].footprint.status, Status::edge_on);
}

TYPED_TEST(PixelFootprintsTest, AnInvalidCameraMakesEveryPixelInvalid) {
  using S = TypeParam;
  const CameraRays<S> rays = camera_rays(make_camera<S>(Mat4<S>::Zero()));  // singular A
  EXPECT_FALSE(rays.valid());
  std::vector<PixelHit<S>> hits(13, {Vec2<S>(1, 1), Vec2<S>(0.5, 0.5)});
  std::vector<PixelFootprint<S>> out(hits.size());
  pixel_footprints(rays, Sphere<S>{}, hits, std::span(out));
  for (const auto& p : out) {
    EXPECT_FALSE(p.valid());
    EXPECT_EQ(p.footprint.status, rays.status);
  }
}

TYPED_TEST(PixelFootprintsTest, AShortOutputIsAnErrorNotAnOverrun) {
  using S = TypeParam;
  const CameraRays<S> rays = camera_rays(make_camera<S>(Mat4<S>::Identity()));
  const std::vector<PixelHit<S>> hits(9, {Vec2<S>(1, 1), Vec2<S>(0.5, 0.5)});
  std::vector<PixelFootprint<S>> out(8), enough(9);
  std::vector<Neighborhood<S>> nb(8);
  EXPECT_THROW(pixel_footprints(rays, Sphere<S>{}, hits, std::span(out)), std::length_error);
  EXPECT_THROW(pixel_footprints(rays, Sphere<S>{}, hits, std::span(enough), std::span(nb)),
               std::length_error);
}

TYPED_TEST(PixelFootprintsTest, FullBlocksAreWrittenByTilesUnderAvx2) {
  // As for neighbourhoods: the AVX2 write-out assumes PixelFootprint's layout and falls back
  // to field by field without it; expect_same_under_every_simd_level compares the values.
  using S = TypeParam;
  if (!test::expect_exactly_under_avx2([] { return detail::tiled_footprint_write_out<S>(); }))
    GTEST_SKIP() << "this CPU has no AVX2: only the field-by-field write-out runs";
}

TEST(PixelFootprintsTest, TheOverheadPinholeSeesTheCentreTexelScale) {
  // An independent closed form: a plane z = 0 under the overhead camera, (u, v) = (x, y)
  // over [−1, 1]² → [0, 1]² (edge 2). At the image centre one pixel spans
  // 2·4·tan(0.4)/64 world units, i.e. half that in (u, v); the axes are aligned, with v
  // running against j (the camera's y points down the screen, up = +y).
  const CameraRays<double> rays = camera_rays(overhead<double>());
  const Plane<double> plane{Vec3<double>(-1, -1, 0), Vec3<double>(2, 0, 0), Vec3<double>(0, 2, 0)};
  std::vector<PixelHit<double>> hits = {{Vec2<double>(32, 32), Vec2<double>(0.5, 0.5)}};
  std::vector<PixelFootprint<double>> out(1);
  pixel_footprints(rays, plane, hits, std::span(out));
  ASSERT_TRUE(out[0].valid());
  const double texel = 2 * 4 * std::tan(0.4) / 64 / 2;
  const Mat2<double> j = out[0].footprint.duv_dij;
  EXPECT_NEAR(std::abs(j(0, 0)), texel, 1e-12);
  EXPECT_NEAR(std::abs(j(1, 1)), texel, 1e-12);
  EXPECT_NEAR(j(0, 1), 0, 1e-12);
  EXPECT_NEAR(j(1, 0), 0, 1e-12);
  EXPECT_NEAR(out[0].ellipse.major_diameter, texel, 1e-12);
  EXPECT_NEAR(out[0].ellipse.minor_diameter, texel, 1e-12);
}

}  // namespace
}  // namespace dgtex
