// Texture-to-screen Jacobians (§7, §8) against the arbiter: (u,v) from actually casting the §5
// ray through neighbouring pixels and intersecting the real surface, differenced with
// Richardson central differences (h = 10⁻² px). ≥ 10³ seeded cases per surface and camera
// (perspective, orthographic, oblique), float and double. Routes compared: §7.1 tangents,
// §8 slide of the camera's screen tangents, and the §6 ray differentials transferred to the
// hit and slid onto the surface (Igehy) — plus §7.1.1, §7.2 and §7.3 where they apply.
// Tolerances (relative to |J|): double 2e-6 (the FD arbiter is good to ~1e-9); float 3e-3
// (float camera inverse and projection rounding, against the double arbiter).
#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"

#include <gtest/gtest.h>

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/math/projective_map.hpp"
#include "footprint/ray_cast.hpp"

namespace dgtex {
namespace {

using test::CameraKind;
using test::kKinds;

template <class S>
class TextureJacobianTest : public ::testing::Test {
 protected:
  const double tol = test::tolerance<S>(2e-6, 3e-3);
};
TYPED_TEST_SUITE(TextureJacobianTest, test::Scalars);

using test::View;

/// 1000 visible, non-grazing views of `surface` under cameras of `kind`.
template <class Surface>
std::vector<View> random_views(const Surface& surface, CameraKind kind, double v_lo, double v_hi,
                               unsigned seed, int count = 1000) {
  auto g = test::rng(seed);
  std::vector<View> views;
  for (int tries = 0; int(views.size()) < count && tries < 50 * count; ++tries)
    if (const auto view = test::random_view(g, surface, kind, v_lo, v_hi)) views.push_back(*view);
  return views;
}

double relative(const Mat2<double>& a, const Mat2<double>& ref) {
  return (a - ref).norm() / ref.norm();
}

template <class S, class Surface>
void expect_all_routes_match(const Surface& surface, double v_lo, double v_hi, double tol,
                             unsigned seed) {
  for (CameraKind kind : kKinds) {
    SCOPED_TRACE(test::name(kind));
    const auto views = random_views(surface, kind, v_lo, v_hi, seed);
    ASSERT_EQ(views.size(), 1000u);
    double worst = 0;
    for (const View& w : views) {
      const Camera<S> cam = make_camera<S>(w.camera.screen_from_world.template cast<S>());
      const Vec3<S> x = w.nb.position.template cast<S>();
      const Vec3<S> n = w.nb.normal.template cast<S>();
      const Mat23<S> t = w.nb.tangents.template cast<S>();
      // §7.1, method of tangents.
      const auto j71 = jacobian_by_tangents(cam.screen_from_world, x, t);
      ASSERT_TRUE(j71.valid()) << to_string(j71.status);
      const double e71 = relative(j71.duv_dij.template cast<double>(), w.jfd);
      // §8, the camera's screen tangents slid along t_k onto the tangent plane.
      const auto j8 = jacobian_by_slide(cam, x, n, t);
      ASSERT_TRUE(j8.valid()) << to_string(j8.status);
      const double e8 = relative(j8.duv_dij.template cast<double>(), w.jfd);
      // §6 + §8: the pixel's ray differentials, transferred to the hit and slid (Igehy) — the
      // data path's stage, jacobian_at_hit().
      const auto rd = camera_ray_differentials(cam, w.ij.template cast<S>().eval());
      ASSERT_TRUE(rd.valid());
      const auto jrd = jacobian_at_hit(rd, x, n, t);
      ASSERT_TRUE(jrd.valid()) << to_string(jrd.status);
      const double erd = relative(jrd.duv_dij.template cast<double>(), w.jfd);
      // The same through a map's gradient: (u,v)'s gradient on the tangent plane, (G⁻¹T)ᵀ.
      const Mat23<S> g_t = (t * t.transpose()).inverse() * t;
      const auto jmap = jacobian_at_hit_by_map(rd, x, n, Mat32<S>(g_t.transpose()));
      ASSERT_TRUE(jmap.valid()) << to_string(jmap.status);
      const double emap = relative(jmap.duv_dij.template cast<double>(), w.jfd);
      worst = std::max({worst, e71, e8, erd, emap});
      ASSERT_LE(e71, tol) << "§7.1 at ij=" << w.ij;
      ASSERT_LE(e8, tol) << "§8 at ij=" << w.ij;
      ASSERT_LE(erd, tol) << "ray differentials at ij=" << w.ij;
      ASSERT_LE(emap, tol) << "ray differentials through a map at ij=" << w.ij;
    }
    ::testing::Test::RecordProperty(std::string("worst_") + test::name(kind),
                                    std::to_string(worst));
  }
}

TYPED_TEST(TextureJacobianTest, PlaneMatchesRayCastFiniteDifferences) {
  using S = TypeParam;
  const Plane<double> plane{Vec3<double>(-1, -1, 0.2), Vec3<double>(2, 0.3, 0),
                            Vec3<double>(-0.4, 1.5, 0.5)};
  expect_all_routes_match<S>(plane, 0, 1, this->tol, 101);
}

TYPED_TEST(TextureJacobianTest, SphereMatchesRayCastFiniteDifferences) {
  using S = TypeParam;
  expect_all_routes_match<S>(Sphere<double>{1.5}, 0.05, 0.95, this->tol, 102);
}

TYPED_TEST(TextureJacobianTest, TorusMatchesRayCastFiniteDifferences) {
  using S = TypeParam;
  expect_all_routes_match<S>(Torus<double>{2, 0.7}, 0, 1, this->tol, 103);
}

TYPED_TEST(TextureJacobianTest, BezierPatchMatchesRayCastFiniteDifferences) {
  using S = TypeParam;
  expect_all_routes_match<S>(BezierPatch<double>::example(), 0, 1, this->tol, 104);
}

TEST(TextureJacobianTest, SeparatedScreenMapEqualsTheDirectForm) {
  // §7.1.1 with A = A′·D against §7.1; and the misreading that puts D inside the inverse is
  // far off (formulas.md [7.1.1-misread]).
  auto g = test::rng(105);
  const Torus<double> torus;
  for (int k = 0; k < 1000; ++k) {
    const Vec2<double> uv = test::uniform_vector<2>(g, 0, 1);
    const auto nb = neighborhood(torus, uv(0), uv(1));
    const auto view =
        look_at_view<double>(nb.position + 4 * nb.normal, nb.position, Vec3<double>(0.3, 1, 0.2));
    if (!view) continue;
    const Mat4<double> a_prime = *view * perspective_projection<double>(0.9, 1.5, 0.1, 50);
    const Mat4<double> d = screen_map<double>(1920, 1080);
    const auto sep = jacobian_by_tangents_separated(a_prime, d, nb.position, nb.tangents);
    const auto direct = jacobian_by_tangents(Mat4<double>(a_prime * d), nb.position, nb.tangents);
    ASSERT_TRUE(sep.valid() && direct.valid());
    ASSERT_LE(relative(sep.duv_dij, direct.duv_dij), 1e-12);
  }
}

/// The plane p = o + u a + v b seen by a perspective camera: its texture → screen map is
/// projective, so §7.2 (from the §10.2 pipeline and from §7.3 correspondences) is exact too.
TEST(TextureJacobianTest, ProjectiveRoutesAgreeWithTangentsOnAPlane) {
  const Plane<double> plane{Vec3<double>(-1, -1, 0), Vec3<double>(2, 0.2, 0.1),
                            Vec3<double>(0.3, 2, -0.2)};
  int mild_far_off = 0;
  for (CameraKind kind : kKinds) {
    const auto views = random_views(plane, kind, 0, 1, 107, 300);
    for (const View& w : views) {
      const Mat4<double>& a = w.camera.screen_from_world;
      // §10.2: B = R_tex·A·P with R_tex the plane's [u v 1] → [x y z 1] (3×4), then the adjugate.
      Eigen::Matrix<double, 3, 4> r_tex;
      r_tex << plane.edge_u, 0, plane.edge_v, 0, plane.origin, 1;
      Eigen::Matrix<double, 4, 3> p = Eigen::Matrix<double, 4, 3>::Zero();
      p(0, 0) = p(1, 1) = p(3, 2) = 1;  // drops depth
      const Mat3<double> b = r_tex * a * p;
      const auto j72 = jacobian_from_projective_map(Mat3<double>(adjugate(b)), w.ij);
      ASSERT_TRUE(j72.valid());
      ASSERT_LE(relative(j72.duv_dij, w.jfd), 2e-6) << test::name(kind);
      // §7.3 from three projected plane points with their clip w.
      std::array<Correspondence<double>, 3> c;
      const Vec2<double> uvs[3] = {{0.1, 0.2}, {0.9, 0.3}, {0.4, 0.8}};
      for (int m = 0; m < 3; ++m) {
        const Vec3<double> x = plane.derivatives(uvs[m](0), uvs[m](1)).position;
        const ScreenPoint<double> sp = project(w.camera, x);
        c[m] = {sp.ij, uvs[m], sp.w};
      }
      const auto m73 = projective_map_from_correspondences(c);
      ASSERT_TRUE(m73.has_value());
      const auto j73 = jacobian_from_projective_map(*m73, w.ij);
      ASSERT_LE(relative(j73.duv_dij, w.jfd), 2e-6) << test::name(kind);
      // The "mild perspective" approximation: exact for parallel projection, off otherwise.
      const double mild =
          relative(jacobian_mild_perspective_approximation(*m73, w.ij).duv_dij, w.jfd);
      if (kind == CameraKind::perspective) {
        mild_far_off += mild > 1e-3;
      } else {
        ASSERT_LE(mild, 1e-6);
      }
    }
  }
  EXPECT_GT(mild_far_off, 200);  // of 300 perspective views
}

TEST(TextureJacobianTest, CorrespondencesWithNearestNeighbours) {
  // §7.3 for scattered points: a grid of projected plane points; each point's Jacobian from its
  // two nearest neighbours is exact for the plane (the map is one projective map).
  const Plane<double> plane;
  const auto views = random_views(plane, CameraKind::perspective, 0, 1, 109, 20);
  for (const View& w : views) {
    std::vector<Correspondence<double>> pts;
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b) {
        const Vec2<double> uv(0.1 + 0.2 * a + 0.01 * b, 0.1 + 0.2 * b);
        const ScreenPoint<double> sp = project(w.camera, plane.derivatives(uv(0), uv(1)).position);
        pts.push_back({sp.ij, uv, sp.w});
      }
    const auto js = jacobians_from_correspondences(pts);
    ASSERT_EQ(js.size(), pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      ASSERT_TRUE(js[k].valid());
      const auto exact = jacobian_by_tangents(
          w.camera.screen_from_world, plane.derivatives(pts[k].uv(0), pts[k].uv(1)).position,
          neighborhood(plane, 0.5, 0.5).tangents);
      ASSERT_LE(relative(js[k].duv_dij, exact.duv_dij), 1e-8);
    }
  }
}

TEST(TextureJacobianTest, SolidTextureJacobianMatchesRayCastFiniteDifferences) {
  // §8, 3-D: [u v w] = (x − o)·P⁻¹ for a solid parametrization x = [u v w 1]·[P; o]. Arbiter:
  // FD of the solid coordinates of ray-cast hit points on a torus.
  const Torus<double> torus{2, 0.7};
  Mat3<double> p;
  p << 0.5, 0.1, 0, -0.2, 0.8, 0.3, 0.1, 0, 1.2;  // ∂(x,y,z)/∂(u,v,w)
  const Vec3<double> o(0.3, -0.2, 0.1);
  const Mat3<double> pinv = p.inverse();
  const auto views = random_views(torus, CameraKind::perspective, 0, 1, 110);
  for (const View& w : views) {
    auto uvw = [&](double di, double dj) {
      const auto hit = test::cast(w.camera, torus, Vec2<double>(w.ij(0) + di, w.ij(1) + dj),
                                  Vec3<double>(w.nb.uv(0), w.nb.uv(1), w.t));
      return Vec3<double>((torus.derivatives((*hit)(0), (*hit)(1)).position - o) * pinv);
    };
    Mat23<double> fd;
    fd << test::derivative([&](double t) { return uvw(t, 0); }, 1e-2),
        test::derivative([&](double t) { return uvw(0, t); }, 1e-2);
    const ScreenTangents<double> st = screen_tangents(w.camera, w.nb.position);
    const Mat23<double> xh = slide_onto_surface(st.tij, st.tk, w.nb.normal);
    const auto j = solid_jacobian_from_surface_differentials(xh, p);
    ASSERT_TRUE(j.valid());
    ASSERT_LE((j.duvw_dij - fd).norm() / fd.norm(), 2e-6);
  }
}

TEST(TextureJacobianTest, SlidDifferentialsLieInTheTangentPlane) {
  const Vec3<double> n = Vec3<double>(0.2, -0.3, 1).normalized();
  const Vec3<double> d = Vec3<double>(0.1, 0.4, -1).normalized();
  Mat23<double> x;
  x << 1, 2, 3, -0.5, 0.7, 0.2;
  const Mat23<double> xh = slide_onto_surface(x, d, n);
  EXPECT_LT((xh * n.transpose()).norm(), 1e-15);  // ⊥ n
  const Mat23<double> moved = xh - x;             // along d only
  EXPECT_LT((moved.row(0).cross(d)).norm(), 1e-15);
  EXPECT_LT((moved.row(1).cross(d)).norm(), 1e-15);
}

}  // namespace
}  // namespace dgtex
