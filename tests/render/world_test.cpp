// The World: exact intersection of the analytic shapes (checked against their parametric
// surfaces), Embree meshes (checked against the analytic sphere they tessellate), and loading
// errors that name the file and the scene element.
#include "dgtex/render/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/tessellate.hpp"
#include "dgtex/render/scene_json.hpp"
#include "support/finite_differences.hpp"

namespace dgtex::render {
namespace {

Scene one_object(ObjectDesc o) {
  Scene s;
  s.source = "test";
  s.materials.push_back(MaterialDesc{});
  o.material = 0;
  s.objects.push_back(o);
  return s;
}

/// A transform with rotation, non-uniform scale and translation.
void transform(ObjectDesc& o) {
  const Mat3<double> r = Eigen::AngleAxisd(0.7, Vec3<double>(1, 2, 3).normalized().transpose())
                             .toRotationMatrix()
                             .transpose();
  o.linear = Vec3<double>(1.5, 0.8, 1.1).asDiagonal() * r;
  o.translation = Vec3<double>(0.3, -0.2, 0.5);
}

/// The parametric surface point of a hit, through the object's transform.
Vec3<double> surface_point(const ObjectDesc& o, const Vec2<double>& uv) {
  Vec3<double> x;
  switch (o.kind) {
    case ObjectDesc::Kind::plane:
      x = Plane<double>{}.position(uv(0), uv(1));
      break;
    case ObjectDesc::Kind::sphere:
      x = Sphere<double>{o.radius}.position(uv(0), uv(1));
      break;
    case ObjectDesc::Kind::torus:
      x = Torus<double>{o.radius, o.minor_radius}.position(uv(0), uv(1));
      break;
    case ObjectDesc::Kind::cone:
      x = Cone<double>{o.radius, o.height}.position(uv(0), uv(1));
      break;
    case ObjectDesc::Kind::bilinear_patch:
      x = BilinearPatch<double>{}.position(uv(0), uv(1));
      break;
    case ObjectDesc::Kind::bezier_patch:
      x = BezierPatch<double>::example().position(uv(0), uv(1));
      break;
    default:
      x = Cylinder<double>{o.radius, o.height}.position(uv(0), uv(1));
      x(2) -= o.height / 2;
  }
  return x * o.linear + o.translation;
}

TEST(World, AnalyticHitsLieOnTheParametricSurface) {
  auto g = test::rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  // Cones are closed-form quadrics; the patches start Newton from an Embree tessellation, and
  // a hit counts as exact when it lies on the patch to 1e-9 (a grazing ray whose refinement
  // does not converge keeps the tessellated hit: allowed for at most 1% of the hits).
  using K = ObjectDesc::Kind;
  for (const K kind :
       {K::plane, K::sphere, K::cylinder, K::cone, K::torus, K::bilinear_patch, K::bezier_patch}) {
    ObjectDesc o;
    o.kind = kind;
    o.radius = 0.9;
    o.minor_radius = 0.35;
    o.height = 1.6;
    transform(o);
    const WorldLoad w = World::load(one_object(o));
    ASSERT_TRUE(w.ok()) << w.error;
    int hits = 0, inexact = 0;
    for (int k = 0; k < 2000; ++k) {
      Vec3<double> origin, aim;  // drawn in order: a call's arguments are not sequenced
      origin << u(g), u(g), u(g);
      aim << u(g), u(g), u(g);
      origin = 4 * origin.normalized();
      aim = 0.8 * aim + o.translation;
      const Vec3<double> d = (aim - origin).normalized();
      SurfaceHit h;
      if (!w.world->intersect(origin, d, 0, 1e9, h)) continue;
      ++hits;
      EXPECT_NEAR((h.surface.position - (origin + h.t * d)).norm(), 0, 1e-9);
      const double off = (surface_point(o, h.surface.uv) - h.surface.position).norm();
      const bool patch = kind == K::bilinear_patch || kind == K::bezier_patch;
      if (off > 1e-9) ++inexact;
      EXPECT_LT(off, patch ? 1e-3 : 1e-9)
          << int(kind) << " obj " << h.object_position << " uv " << h.surface.uv;
      if (!h.surface.valid()) continue;
      EXPECT_NEAR(h.geometric_normal.norm(), 1, 1e-12);
      EXPECT_NEAR(h.geometric_normal.dot(h.surface.tangents.row(0)), 0, 1e-9);
      EXPECT_NEAR(h.geometric_normal.dot(h.surface.tangents.row(1)), 0, 1e-9);
      // Nothing closer: the segment up to just before the hit is free.
      EXPECT_FALSE(w.world->occluded(origin, d, 0, h.t * (1 - 1e-9)));
    }
    EXPECT_GT(hits, 300) << int(kind);
    EXPECT_LE(inexact, hits / 100) << int(kind);
  }
}

// The closed forms run only for rays that meet each object's bounding ball inside their t
// interval (and, for the torus, its slab |z| ≤ r): a cull that dropped a true hit would show as
// a miss here. Rays aimed at random points of the surface — from far away, from inside the ball,
// grazing the rim — must hit it at or before that point, in any interval around it.
TEST(World, BoundingBallsNeverDropAHit) {
  auto g = test::rng(11);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  using K = ObjectDesc::Kind;
  for (const K kind : {K::plane, K::sphere, K::cylinder, K::cone, K::torus}) {
    ObjectDesc o;
    o.kind = kind;
    o.radius = 0.9;
    o.minor_radius = 0.35;
    o.height = 1.6;
    if (kind == K::plane) o.size = Vec2<double>(2.0, 1.2);
    transform(o);
    const WorldLoad w = World::load(one_object(o));
    ASSERT_TRUE(w.ok()) << w.error;
    int misses = 0;
    for (int k = 0; k < 20000; ++k) {
      const double pu = u(g), pv = u(g);
      Vec2<double> uv(pu, pv);
      if (kind == K::plane) uv = Vec2<double>((pu - 0.5) * o.size(0), (pv - 0.5) * o.size(1));
      const Vec3<double> aim = surface_point(o, uv);
      Vec3<double> dir;  // drawn in order: a call's arguments are not sequenced
      dir << s(g), s(g), s(g);
      if (!(dir.norm() > 1e-3)) continue;
      dir.normalize();
      // From 0.01 to 100 units before the point; t measured along a non-unit direction.
      const double dist = std::pow(10.0, -2 + 4 * u(g)), scale = 0.5 + u(g);
      const Vec3<double> origin = aim - dist * dir, d = dir * scale;
      const double t_aim = dist / scale;
      const double t_min = t_aim * u(g) * (k % 2), t_max = t_aim * (1 + 1e-6 + u(g));
      SurfaceHit h;
      if (!w.world->intersect(origin, d, t_min, t_max, h)) {
        ++misses;
        continue;
      }
      EXPECT_GT(h.t, t_min);
      EXPECT_LE(h.t, t_aim * (1 + 1e-7)) << int(kind);
      EXPECT_TRUE(w.world->occluded(origin, d, t_min, t_max));
    }
    EXPECT_EQ(misses, 0) << int(kind);
  }
}

TEST(World, PatchHitsFindTheAimedParameters) {
  // Rays from above aimed at random patch points (u*, v*) return exactly those parameters
  // (the patches are height fields over the xy plane seen from above, so the aimed point is
  // the first hit), with a valid neighbourhood whose normal is the patch's own.
  auto g = test::rng(11);
  std::uniform_real_distribution<double> r01(0.02, 0.98), r(-1, 1);
  for (const auto kind : {ObjectDesc::Kind::bilinear_patch, ObjectDesc::Kind::bezier_patch}) {
    ObjectDesc o;
    o.kind = kind;
    const WorldLoad w = World::load(one_object(o));
    ASSERT_TRUE(w.ok()) << w.error;
    for (int k = 0; k < 500; ++k) {
      Vec2<double> target;  // drawn in order: a call's arguments are not sequenced
      target << r01(g), r01(g);
      const Vec3<double> x = surface_point(o, target);
      Vec3<double> offset;
      offset << 0.3 * r(g), 0.3 * r(g), 3;
      const Vec3<double> origin = x + offset;
      SurfaceHit h;
      ASSERT_TRUE(w.world->intersect(origin, (x - origin).normalized(), 0, 1e9, h));
      EXPECT_LT((h.surface.uv - target).norm(), 1e-9) << int(kind) << " " << target;
      ASSERT_TRUE(h.surface.valid());
      const Vec3<double> c = h.surface.tangents.row(0).cross(h.surface.tangents.row(1));
      EXPECT_NEAR(std::abs(c.normalized().dot(h.geometric_normal)), 1, 1e-12);
    }
  }
}

TEST(World, SphereFromOutsideAndInsideAndItsPole) {
  ObjectDesc o;
  o.kind = ObjectDesc::Kind::sphere;
  const WorldLoad w = World::load(one_object(o));
  ASSERT_TRUE(w.ok());
  SurfaceHit h;
  ASSERT_TRUE(w.world->intersect(Vec3<double>(5, 0, 0), Vec3<double>(-1, 0, 0), 0, 1e9, h));
  EXPECT_DOUBLE_EQ(h.t, 4);
  EXPECT_NEAR((h.geometric_normal - Vec3<double>(1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(h.surface.mean_curvature, -1, 1e-12);  // outward normal: κ = −1/R
  EXPECT_NEAR(h.surface.gaussian_curvature, 1, 1e-12);
  ASSERT_TRUE(w.world->intersect(Vec3<double>(0, 0, 0), Vec3<double>(0, 1, 0), 0, 1e9, h));
  EXPECT_DOUBLE_EQ(h.t, 1);
  // The north pole: (u,v) has no derivatives (documented fallback: the neighbourhood says
  // why and holds zeros), the closed-form normal still shades, and the interface says why it
  // has no W (the renderer then reflects without differentials).
  ASSERT_TRUE(w.world->intersect(Vec3<double>(0, 0, 5), Vec3<double>(0, 0, -1), 0, 1e9, h));
  EXPECT_EQ(h.surface.status, Status::degenerate_tangents);
  EXPECT_NEAR((h.surface.position - Vec3<double>(0, 0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((h.shading_normal - Vec3<double>(0, 0, 1)).norm(), 0, 1e-12);
  EXPECT_EQ(h.surface.mean_curvature, 0);
  EXPECT_EQ(h.interface(Vec3<double>(0, 0, -1)).status, Status::degenerate_tangents);
}

TEST(World, TorusHitsAreTheQuarticsSmallestRoot) {
  ObjectDesc o;
  o.kind = ObjectDesc::Kind::torus;
  o.radius = 2;
  o.minor_radius = 0.5;
  const WorldLoad w = World::load(one_object(o));
  SurfaceHit h;
  // Along the x axis from far away: the outer equator at x = 2.5, then (inside) x = 1.5.
  ASSERT_TRUE(w.world->intersect(Vec3<double>(1e4, 0, 0), Vec3<double>(-1, 0, 0), 0, 1e9, h));
  EXPECT_NEAR(h.t, 1e4 - 2.5, 1e-9);
  EXPECT_NEAR(h.surface.mean_curvature, -(1 / 0.5 + 1 / 2.5) / 2,
              1e-9);  // both κ toward the inside
  ASSERT_TRUE(w.world->intersect(Vec3<double>(2, 0, 0), Vec3<double>(-1, 0, 0), 0, 1e9, h));
  EXPECT_NEAR(h.t, 0.5, 1e-12);  // from inside the tube
  // Through the hole, and grazing above the top (z = 0.5 + ε): no hit.
  EXPECT_FALSE(w.world->intersect(Vec3<double>(0, 0, 5), Vec3<double>(0, 0, -1), 0, 1e9, h));
  EXPECT_FALSE(w.world->intersect(Vec3<double>(5, 0, 0.5001), Vec3<double>(-1, 0, 0), 0, 1e9, h));
  // The inner equator's saddle side (K < 0).
  ASSERT_TRUE(w.world->intersect(Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), 0, 1e9, h));
  EXPECT_NEAR(h.t, 1.5, 1e-12);
  EXPECT_LT(h.surface.gaussian_curvature, 0);
}

TEST(World, OpenCylinderAndBoundedPlane) {
  ObjectDesc c;
  c.kind = ObjectDesc::Kind::cylinder;
  const WorldLoad wc = World::load(one_object(c));
  SurfaceHit h;
  EXPECT_FALSE(wc.world->intersect(Vec3<double>(0, 0, 5), Vec3<double>(0, 0, -1), 0, 1e9, h));
  ASSERT_TRUE(wc.world->intersect(Vec3<double>(0, 0, 0.5), Vec3<double>(1, 0, 0), 0, 1e9, h));
  EXPECT_DOUBLE_EQ(h.t, 1);
  EXPECT_NEAR(h.surface.uv(1), 0.75, 1e-12);  // z = 0.5 of [−1, 1]
  ObjectDesc p;
  p.kind = ObjectDesc::Kind::plane;
  p.size = Vec2<double>(2, 1);
  const WorldLoad wp = World::load(one_object(p));
  EXPECT_TRUE(wp.world->intersect(Vec3<double>(0.9, 0.4, 1), Vec3<double>(0, 0, -1), 0, 1e9, h));
  EXPECT_FALSE(wp.world->intersect(Vec3<double>(0.9, 0.6, 1), Vec3<double>(0, 0, -1), 0, 1e9, h));
  // Parallel to the plane, degenerate and non-finite rays: no hit, no NaN.
  EXPECT_FALSE(wp.world->intersect(Vec3<double>(0, 0, 1), Vec3<double>(1, 0, 0), 0, 1e9, h));
  EXPECT_FALSE(wp.world->intersect(Vec3<double>(0, 0, 1), Vec3<double>(0, 0, 0), 0, 1e9, h));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wp.world->intersect(Vec3<double>(0, 0, 1), Vec3<double>(nan, 0, -1), 0, 1e9, h));
}

class MeshWorld : public ::testing::Test {
 protected:
  static std::string sphere_file() {
    const std::string path =
        (std::filesystem::temp_directory_path() / "dgtex-world-sphere.gltf").string();
    const Mesh m = tessellate(Sphere<double>{1}, 96, 48, TessellateOptions{0.01, 0.99});
    EXPECT_EQ(save_gltf(m, {}, path), "");
    return path;
  }
};

TEST_F(MeshWorld, EmbreeHitsMatchTheSphereTheyTessellate) {
  ObjectDesc o;
  o.kind = ObjectDesc::Kind::mesh;
  o.path = sphere_file();
  o.translation = Vec3<double>(1, 2, 3);
  const WorldLoad w = World::load(one_object(o));
  ASSERT_TRUE(w.ok()) << w.error;
  auto g = test::rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 500; ++k) {
    Vec3<double> dir;
    do {
      dir << u(g), u(g), u(g);  // drawn in order: a call's arguments are not sequenced
      dir.normalize();
    } while (std::abs(dir(2)) > 0.95);  // away from the cut poles and their sliver triangles
    const Vec3<double> origin = o.translation + 4 * dir;
    SurfaceHit h;
    ASSERT_TRUE(w.world->intersect(origin, -dir, 0, 1e9, h));
    // Chord sagitta R(1 − cos(π/48)) ≈ 2.1e-3 bounds the tessellation error.
    EXPECT_NEAR(h.t, 3, 2.2e-3);
    EXPECT_GT(h.shading_normal.dot(dir), 1 - 1e-4);
    EXPECT_NEAR(h.surface.mean_curvature, -1, 0.03);  // from the interpolated normals' derivative
    EXPECT_NEAR(h.surface.gaussian_curvature, 1, 0.06);
    ASSERT_TRUE(h.surface.valid());
    // The mesh's (u,v) are the sphere's: the hit is where the parametric sphere puts them.
    const Vec3<double> p =
        Sphere<double>{1}.position(h.surface.uv(0), h.surface.uv(1)) + o.translation;
    EXPECT_NEAR((p - h.surface.position).norm(), 0, 5e-3);
  }
}

TEST(World, LoadErrorsNameTheElementAndFile) {
  ObjectDesc o;
  o.kind = ObjectDesc::Kind::mesh;
  o.name = "teapot";
  o.path = "/nonexistent/teapot.obj";
  const WorldLoad w = World::load(one_object(o));
  EXPECT_EQ(w.error, "test: objects[0] (teapot): /nonexistent/teapot.obj: cannot open");
  o.optional = true;
  const WorldLoad w2 = World::load(one_object(o));
  ASSERT_TRUE(w2.ok()) << w2.error;
  ASSERT_EQ(w2.world->warnings().size(), 1u);
  SurfaceHit h;
  EXPECT_FALSE(w2.world->intersect(Vec3<double>(0, 0, 5), Vec3<double>(0, 0, -1), 0, 1e9, h));

  Scene s = one_object(ObjectDesc{});
  TextureDesc t;
  t.name = "photo";
  t.kind = TextureDesc::Kind::image;
  t.path = "/nonexistent/photo.png";
  s.textures.push_back(t);
  const WorldLoad w3 = World::load(s);
  EXPECT_EQ(w3.error.rfind("test: textures.photo: /nonexistent/photo.png", 0), 0u) << w3.error;
  s.textures[0].fallback = TextureDesc::Kind::grid;
  const WorldLoad w4 = World::load(s);
  ASSERT_TRUE(w4.ok()) << w4.error;
  EXPECT_NE(w4.world->warnings().at(0).find("procedural grid"), std::string::npos);
}

TEST(World, ObjMaterialsBecomeTexturedMaterials) {
  ObjectDesc o;
  o.kind = ObjectDesc::Kind::mesh;
  o.path = "/usr/share/assimp/models/OBJ/spider.obj";
  o.file_materials = true;
  const WorldLoad w = World::load(one_object(o));
  ASSERT_TRUE(w.ok()) << w.error;
  // spider.mtl: five materials, each with a map_Kd written as .\name.jpg.
  ASSERT_EQ(w.world->materials().size(), 6u);
  for (std::size_t k = 1; k < 6; ++k)
    EXPECT_GE(w.world->materials()[k].texture, 0);
  EXPECT_EQ(w.world->materials()[3].name, "mesh/HLeibTex");
}

TEST(World, RasterizedCheckerIsExact) {
  TextureDesc t;
  t.squares = 4;
  t.resolution = 64;
  const Image im = rasterize(t);
  ASSERT_EQ(im.width, 64);
  // Texel (0, 63) is at (u,v) near (0,0): square (0,0) has colour a; its right neighbour b.
  EXPECT_FLOAT_EQ(im.at(0, 63, 0), float(t.color_a(0)));
  EXPECT_FLOAT_EQ(im.at(16, 63, 0), float(t.color_b(0)));
  EXPECT_FLOAT_EQ(im.at(15, 63, 0), float(t.color_a(0)));
  EXPECT_FLOAT_EQ(im.at(16, 47, 0), float(t.color_a(0)));
}

}  // namespace
}  // namespace dgtex::render
