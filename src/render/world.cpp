#include "dgtex/render/world.hpp"

#include <embree3/rtcore.h>

#include <unsupported/Eigen/Polynomials>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/mesh/tangents.hpp"
#include "dgtex/mesh/tessellate.hpp"

namespace dgtex::render {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double two_pi = 2 * std::numbers::pi;

/// A triangle mesh in world space with what each hit needs precomputed per face.
struct MeshData {
  int object = -1;
  /// A tessellated parametric patch: only the initial guess of the exact intersection (p, uv,
  /// tri are filled; the shading data come from the patch itself).
  bool patch = false;
  std::vector<Vec3<double>> p, n;
  std::vector<Vec2<double>> uv;
  std::vector<std::array<int, 3>> tri;
  std::vector<VertexTangent> vertex_tangents;
  std::vector<Mat23<double>> face_tangents;
  std::vector<char> face_tangents_ok;
  std::vector<Vec3<double>> face_normal;
  std::vector<Mat3<double>> face_dndx;  ///< derivative of the *unnormalized* interpolated normal
  std::vector<int> face_material;
};

/// Roots of a t² + 2 b t + c = 0 in increasing order (the numerically stable pair).
bool quadratic(double a, double b, double c, double& t0, double& t1) {
  const double disc = b * b - a * c;
  if (!(disc >= 0) || !(a > 0)) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0) {
    t0 = t1 = -b / a;
    return true;
  }
  t0 = q / a;
  t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

/// The real roots of a t² + 2 b t + c = 0 for any sign of a (a cone's quadric), increasing;
/// a = 0 (the ray parallel to a generator) leaves the one root of 2 b t + c = 0.
int quadric_roots(double a, double b, double c, double& t0, double& t1) {
  if (a == 0) {
    if (b == 0) return 0;
    t0 = t1 = -c / (2 * b);
    return 1;
  }
  if (a < 0) a = -a, b = -b, c = -c;
  return quadratic(a, b, c, t0, t1) ? 2 : 0;
}

BilinearPatch<double> bilinear_of(const ObjectDesc& o) {
  BilinearPatch<double> b;
  if (o.control.size() == 4)
    b.p00 = o.control[0], b.p10 = o.control[1], b.p01 = o.control[2], b.p11 = o.control[3];
  return b;
}

BezierPatch<double> bezier_of(const ObjectDesc& o) {
  BezierPatch<double> b = BezierPatch<double>::example();
  if (o.control.size() == 16)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        b.control[std::size_t(i)][std::size_t(j)] = o.control[std::size_t(4 * i + j)];
  return b;
}

/// The patch's derivatives at (u, v), for either patch kind.
SurfaceDerivatives<double> patch_derivatives(const ObjectDesc& o, double u, double v) {
  return o.kind == ObjectDesc::Kind::bilinear_patch ? bilinear_of(o).derivatives(u, v)
                                                    : bezier_of(o).derivatives(u, v);
}

/// Newton's method on p(u, v) = o + t d (object space) from a hit on the patch's tessellation:
/// the exact intersection near it, to rounding. False if it does not converge inside [0, 1]²
/// (grazing rays near a silhouette), and the tessellated hit stands.
bool refine_patch_hit(const ObjectDesc& obj, const Vec3<double>& o, const Vec3<double>& d,
                      Vec2<double>& uv, double& t) {
  Vec3<double> x(uv(0), uv(1), t);
  for (int it = 0; it < 16; ++it) {
    const SurfaceDerivatives<double> s = patch_derivatives(obj, x(0), x(1));
    const Vec3<double> f = s.position - (o + x(2) * d);
    const double scale = s.position.norm() + o.norm() + 1;
    if (f.norm() <= 1e-13 * scale) {
      if (x(0) < -1e-9 || x(0) > 1 + 1e-9 || x(1) < -1e-9 || x(1) > 1 + 1e-9) return false;
      uv = Vec2<double>(std::clamp(x(0), 0.0, 1.0), std::clamp(x(1), 0.0, 1.0));
      t = x(2);
      return true;
    }
    Mat3<double> j;  // row form: dF = [du dv dt]·J
    j << s.dpdu, s.dpdv, -d;
    const Eigen::PartialPivLU<Mat3<double>> lu(j.transpose());
    if (!(std::abs(lu.determinant()) > 0)) return false;
    x -= lu.solve(f.transpose()).transpose();
    if (!x.allFinite()) return false;
    x(0) = std::clamp(x(0), -0.25, 1.25), x(1) = std::clamp(x(1), -0.25, 1.25);
  }
  return false;
}

/// The ray's hits on the torus |x|² + R² − r²)² = 4R²(x² + y²) (the foundation's ImplicitTorus):
/// the real roots of the quartic f(o + t·d), found by Eigen's companion-matrix solver on a
/// ray shifted to its closest approach to the centre (small coefficients), then polished by
/// Newton steps on f itself. Roots in increasing order.
std::vector<double> torus_roots(const Vec3<double>& o0, const Vec3<double>& d, double big_r,
                                double small_r) {
  const double a = d.squaredNorm();
  const double t0 = -o0.dot(d) / a;
  const Vec3<double> o = o0 + t0 * d;
  // Outside the bounding sphere's reach: no roots (and no work).
  const double bound = big_r + small_r;
  if (o.squaredNorm() > bound * bound * (1 + 1e-12)) return {};
  const double r2 = big_r * big_r, b = o.dot(d), c = o.squaredNorm() + r2 - small_r * small_r;
  const double pa = d.head<2>().squaredNorm(), pb = o.head<2>().dot(d.head<2>()),
               pc = o.head<2>().squaredNorm();
  Eigen::Matrix<double, 5, 1> poly;  // increasing powers of t
  poly << c * c - 4 * r2 * pc, 4 * b * c - 8 * r2 * pb, 4 * b * b + 2 * a * c - 4 * r2 * pa,
      4 * a * b, a * a;
  Eigen::PolynomialSolver<double, 4> solver(poly);
  std::vector<double> roots;
  const auto f = [&](double t, double& df) {
    const Vec3<double> x = o + t * d;
    const double s = x.squaredNorm() + r2 - small_r * small_r;
    df = (4 * s * x - 8 * r2 * Vec3<double>(x(0), x(1), 0)).dot(d);
    return s * s - 4 * r2 * x.head<2>().squaredNorm();
  };
  for (const auto& z : solver.roots()) {
    if (std::abs(z.imag()) > 1e-6 * (1 + std::abs(z.real()))) continue;
    double t = z.real();
    for (int k = 0; k < 3; ++k) {
      double df;
      const double v = f(t, df);
      if (!(df != 0)) break;
      const double step = v / df;
      if (!std::isfinite(step) || std::abs(step) > 1e-3 * (1 + std::abs(t))) break;
      t -= step;
    }
    roots.push_back(t0 + t);
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

/// The shape operator's invariants from W restricted to the plane ⊥ n (κ = −dn·dx/dx·dx).
void curvature_from_dndx(const Mat3<double>& w, const Vec3<double>& n, double& k, double& h) {
  Vec3<double> e1 = n.unitOrthogonal();
  const Vec3<double> e2 = n.cross(e1);
  const double a = -e1.dot(e1 * w), c = -e2.dot(e2 * w);
  const double b = -(e1.dot(e2 * w) + e2.dot(e1 * w)) / 2;
  k = a * c - b * b;
  h = (a + c) / 2;
}

SurfaceDerivatives<double> to_world(const SurfaceDerivatives<double>& d, const Mat3<double>& l,
                                    const Vec3<double>& t) {
  SurfaceDerivatives<double> w;
  w.position = d.position * l + t;
  w.dpdu = d.dpdu * l;
  w.dpdv = d.dpdv * l;
  w.d2pdu2 = d.d2pdu2 * l;
  w.d2pdudv = d.d2pdudv * l;
  w.d2pdv2 = d.d2pdv2 * l;
  return w;
}

}  // namespace

Interface<double> SurfaceHit::interface(const Vec3<double>& direction) const {
  Interface<double> s;
  s.position = position;
  s.normal = shading_normal;
  s.dndx = dndx;
  const double dn = direction.dot(shading_normal);
  if (dn > 0) s.normal = -s.normal, s.dndx = -s.dndx;
  s.status = dn == 0 || !std::isfinite(dn) ? Status::edge_on : Status::ok;
  return s;
}

struct World::Impl {
  Scene scene;
  std::vector<MaterialDesc> materials;
  std::vector<Texture> textures;
  std::vector<std::string> warnings;
  std::vector<Mat3<double>> inverse_linear;  ///< per object: L⁻¹
  std::vector<int> analytic;                 ///< objects intersected in closed form
  std::vector<MeshData> meshes;              ///< by Embree geometry id
  bool has_patches = false;                  ///< shadow rays then take the exact path
  RTCDevice device = nullptr;
  RTCScene bvh = nullptr;
  std::string embree_error;

  ~Impl() {
    if (bvh) rtcReleaseScene(bvh);
    if (device) rtcReleaseDevice(device);
  }

  bool intersect_analytic(int id, const Vec3<double>& ow, const Vec3<double>& dw, double t_min,
                          double t_max, SurfaceHit& hit) const;
  void fill_analytic(int id, const Vec3<double>& dw, SurfaceHit& hit) const;
  void fill_mesh(const MeshData& m, int face, double b1, double b2, SurfaceHit& hit) const;
};

bool World::Impl::intersect_analytic(int id, const Vec3<double>& ow, const Vec3<double>& dw,
                                     double t_min, double t_max, SurfaceHit& hit) const {
  const ObjectDesc& obj = scene.objects[std::size_t(id)];
  const Mat3<double>& linv = inverse_linear[std::size_t(id)];
  const Vec3<double> o = (ow - obj.translation) * linv, d = dw * linv;  // object space, same t
  double t = inf;
  const auto accept = [&](double c) {
    if (c > t_min && c < t_max && c < t) t = c;
  };
  switch (obj.kind) {
    case ObjectDesc::Kind::plane: {
      if (d(2) == 0) return false;
      const double c = -o(2) / d(2);
      const Vec3<double> x = o + c * d;
      if ((obj.size(0) == 0 || std::abs(x(0)) <= obj.size(0) / 2) &&
          (obj.size(1) == 0 || std::abs(x(1)) <= obj.size(1) / 2))
        accept(c);
      break;
    }
    case ObjectDesc::Kind::sphere: {
      double t0, t1;
      if (!quadratic(d.squaredNorm(), o.dot(d), o.squaredNorm() - obj.radius * obj.radius, t0, t1))
        return false;
      accept(t1);
      accept(t0);
      break;
    }
    case ObjectDesc::Kind::cylinder: {
      double t0, t1;
      const double r2 = obj.radius * obj.radius;
      if (!quadratic(d.head<2>().squaredNorm(), o.head<2>().dot(d.head<2>()),
                     o.head<2>().squaredNorm() - r2, t0, t1))
        return false;
      for (const double c : {t1, t0})
        if (std::abs(o(2) + c * d(2)) <= obj.height / 2) accept(c);
      break;
    }
    case ObjectDesc::Kind::cone: {
      // x² + y² = (k (h − z))², k = r/h, for 0 ≤ z ≤ h (the base circle at z = 0, open).
      const double k2 = obj.radius * obj.radius / (obj.height * obj.height), hz = obj.height - o(2);
      double t0, t1;
      const int n = quadric_roots(d.head<2>().squaredNorm() - k2 * d(2) * d(2),
                                  o.head<2>().dot(d.head<2>()) + k2 * hz * d(2),
                                  o.head<2>().squaredNorm() - k2 * hz * hz, t0, t1);
      for (int r = 0; r < n; ++r) {
        const double c = r == 0 ? t0 : t1, z = o(2) + c * d(2);
        if (z >= 0 && z <= obj.height) accept(c);
      }
      break;
    }
    case ObjectDesc::Kind::torus:
      for (const double c : torus_roots(o, d, obj.radius, obj.minor_radius))
        accept(c);
      break;
    case ObjectDesc::Kind::bilinear_patch:
    case ObjectDesc::Kind::bezier_patch:
    case ObjectDesc::Kind::mesh:
      return false;  // through Embree (patches: then refined exactly)
  }
  if (t == inf) return false;
  hit.t = t;
  hit.object = id;
  hit.material = obj.material;
  hit.position = ow + t * dw;
  hit.object_position = o + t * d;
  return true;
}

void World::Impl::fill_analytic(int id, const Vec3<double>& dw, SurfaceHit& hit) const {
  (void)dw;
  const ObjectDesc& obj = scene.objects[std::size_t(id)];
  const Mat3<double>& linv = inverse_linear[std::size_t(id)];
  const Vec3<double>& x = hit.object_position;
  SurfaceDerivatives<double> d;
  Vec2<double> uv = hit.uv;  // patches: set by the refinement; the others invert below
  Vec3<double> n_object = Vec3<double>::UnitZ();  // the closed-form normal, for degenerate points
  switch (obj.kind) {
    case ObjectDesc::Kind::plane:
      uv = Vec2<double>(x(0), x(1));
      d = Plane<double>{}.derivatives(uv(0), uv(1));
      n_object = Vec3<double>(0, 0, 1);
      break;
    case ObjectDesc::Kind::sphere: {
      double u = std::atan2(x(1), x(0)) / two_pi;
      if (u < 0) u += 1;
      const double v = std::asin(std::clamp(x(2) / obj.radius, -1.0, 1.0)) / std::numbers::pi + 0.5;
      uv = Vec2<double>(u, v);
      d = Sphere<double>{obj.radius}.derivatives(u, v);
      n_object = x / obj.radius;
      break;
    }
    case ObjectDesc::Kind::cylinder: {
      double u = std::atan2(x(1), x(0)) / two_pi;
      if (u < 0) u += 1;
      const double v = x(2) / obj.height + 0.5;
      uv = Vec2<double>(u, v);
      d = Cylinder<double>{obj.radius, obj.height}.derivatives(u, v);
      d.position(2) -= obj.height / 2;  // centred on the origin
      n_object = Vec3<double>(x(0), x(1), 0) / obj.radius;
      break;
    }
    case ObjectDesc::Kind::torus: {
      // Invert the Torus parametrization: φ = 2πu about z, ψ = 2πv about the tube.
      const double rho = std::hypot(x(0), x(1));
      double u = std::atan2(x(1), x(0)) / two_pi, v = std::atan2(x(2), rho - obj.radius) / two_pi;
      if (u < 0) u += 1;
      if (v < 0) v += 1;
      uv = Vec2<double>(u, v);
      d = Torus<double>{obj.radius, obj.minor_radius}.derivatives(u, v);
      const Vec3<double> ring(obj.radius * x(0) / rho, obj.radius * x(1) / rho, 0);
      n_object = (x - ring).normalized();
      break;
    }
    case ObjectDesc::Kind::cone: {
      double u = std::atan2(x(1), x(0)) / two_pi;
      if (u < 0) u += 1;
      uv = Vec2<double>(u, std::clamp(x(2) / obj.height, 0.0, 1.0));
      d = Cone<double>{obj.radius, obj.height}.derivatives(uv(0), uv(1));
      const double rho = std::hypot(x(0), x(1));  // the apex has no normal: +z stands in
      if (rho > 0)
        n_object = Vec3<double>(x(0) / rho, x(1) / rho, obj.radius / obj.height).normalized();
      break;
    }
    case ObjectDesc::Kind::bilinear_patch:
    case ObjectDesc::Kind::bezier_patch: {
      d = patch_derivatives(obj, uv(0), uv(1));  // uv: the refined hit's, no inversion
      const Vec3<double> c = d.dpdu.cross(d.dpdv);
      if (c.norm() > 0) n_object = c.normalized();
      break;
    }
    case ObjectDesc::Kind::mesh:
      return;
  }
  hit.uv = uv;
  const Neighborhood<double> nb =
      neighborhood_from_derivatives(to_world(d, obj.linear, obj.translation), uv);
  if (nb.valid()) {
    hit.geometric_normal = hit.shading_normal = nb.normal;
    hit.tangents = hit.shading_tangents = nb.tangents;
    hit.has_tangents = true;
    const Mat23<double> g_t = nb.metric.inverse() * nb.tangents;  // G⁻¹T
    hit.dndx = -(g_t.transpose() * nb.curvature * g_t);           // W = −TᵀG⁻¹DG⁻¹T
    hit.gaussian_curvature = nb.gaussian_curvature;
    hit.mean_curvature = nb.mean_curvature;
    return;
  }
  // A pole of the sphere: (u,v) has no derivatives there (Status on the texture lookup), but
  // the normal and its derivative are those of the sphere itself.
  const Vec3<double> nw = n_object * linv.transpose();
  hit.geometric_normal = hit.shading_normal = nw.normalized();
  hit.has_tangents = false;
  if (obj.kind == ObjectDesc::Kind::sphere) {
    const Mat3<double> p =
        Mat3<double>::Identity() - hit.shading_normal.transpose() * hit.shading_normal;
    hit.dndx = linv * (Mat3<double>::Identity() / obj.radius) * linv.transpose() * p / nw.norm();
    curvature_from_dndx(hit.dndx, hit.shading_normal, hit.gaussian_curvature, hit.mean_curvature);
  }
}

void World::Impl::fill_mesh(const MeshData& m, int face, double b1, double b2,
                            SurfaceHit& hit) const {
  const auto& t = m.tri[std::size_t(face)];
  const double b0 = 1 - b1 - b2;
  hit.material = m.face_material[std::size_t(face)];
  hit.object = m.object;
  hit.position = b0 * m.p[t[0]] + b1 * m.p[t[1]] + b2 * m.p[t[2]];
  hit.geometric_normal = m.face_normal[std::size_t(face)];
  const Vec3<double> n = b0 * m.n[t[0]] + b1 * m.n[t[1]] + b2 * m.n[t[2]];
  const double len = n.norm();
  hit.shading_normal = len > 0 ? Vec3<double>(n / len) : hit.geometric_normal;
  // d(n/|n|) = dn (I − n̂ᵀn̂)/|n|.
  const Mat3<double> p =
      Mat3<double>::Identity() - hit.shading_normal.transpose() * hit.shading_normal;
  hit.dndx =
      len > 0 ? Mat3<double>(m.face_dndx[std::size_t(face)] * p / len) : Mat3<double>::Zero();
  curvature_from_dndx(hit.dndx, hit.shading_normal, hit.gaussian_curvature, hit.mean_curvature);
  if (!m.uv.empty()) hit.uv = b0 * m.uv[t[0]] + b1 * m.uv[t[1]] + b2 * m.uv[t[2]];
  hit.has_tangents = m.face_tangents_ok[std::size_t(face)] != 0;
  hit.tangents = m.face_tangents[std::size_t(face)];
  if (!m.vertex_tangents.empty()) {
    for (int r = 0; r < 2; ++r) {
      Vec3<double> v = Vec3<double>::Zero();
      for (int k = 0; k < 3; ++k) {
        const VertexTangent& vt = m.vertex_tangents[std::size_t(t[k])];
        v += (k == 0 ? b0 : k == 1 ? b1 : b2) * (r == 0 ? vt.dpdu : vt.dpdv);
      }
      hit.shading_tangents.row(r) = v;
    }
  }
}

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

const Scene& World::scene() const {
  return impl_->scene;
}
const std::vector<MaterialDesc>& World::materials() const {
  return impl_->materials;
}
const Texture& World::texture(int index) const {
  return impl_->textures[std::size_t(index)];
}
const std::vector<std::string>& World::warnings() const {
  return impl_->warnings;
}

bool World::intersect(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                      double t_max, SurfaceHit& hit) const {
  if (!origin.allFinite() || !direction.allFinite() || !(direction.squaredNorm() > 0)) return false;
  bool found = false;
  for (const int id : impl_->analytic)
    if (impl_->intersect_analytic(id, origin, direction, t_min, found ? hit.t : t_max, hit))
      found = true;
  int mesh = -1, face = -1;
  double b1 = 0, b2 = 0;
  const double analytic_t = found ? hit.t : inf;  // hit holds that object's data
  if (impl_->bvh) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = float(origin(0)), rh.ray.org_y = float(origin(1)),
    rh.ray.org_z = float(origin(2));
    rh.ray.dir_x = float(direction(0)), rh.ray.dir_y = float(direction(1)),
    rh.ray.dir_z = float(direction(2));
    rh.ray.tnear = float(t_min);
    rh.ray.tfar = float(std::min(found ? hit.t : t_max, double(std::numeric_limits<float>::max())));
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->bvh, &context, &rh);
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      mesh = int(rh.hit.geomID), face = int(rh.hit.primID), b1 = rh.hit.u, b2 = rh.hit.v;
      hit.t = rh.ray.tfar;
      found = true;
    }
  }
  if (!found) return false;
  if (mesh >= 0 && impl_->meshes[std::size_t(mesh)].patch) {
    // The tessellation's hit is the initial guess; Newton finds the patch's own intersection.
    const MeshData& m = impl_->meshes[std::size_t(mesh)];
    const auto& tri = m.tri[std::size_t(face)];
    Vec2<double> uv = (1 - b1 - b2) * m.uv[tri[0]] + b1 * m.uv[tri[1]] + b2 * m.uv[tri[2]];
    const ObjectDesc& obj = impl_->scene.objects[std::size_t(m.object)];
    const Mat3<double>& linv = impl_->inverse_linear[std::size_t(m.object)];
    const Vec3<double> o = (origin - obj.translation) * linv, d = direction * linv;
    double t = hit.t;
    if (refine_patch_hit(obj, o, d, uv, t)) {
      if (!(t > t_min && t < std::min(t_max, analytic_t))) {
        // The patch's exact hit lies outside the interval (its tessellation did not): no hit
        // on it here; the closer analytic object, if any, stands.
        if (analytic_t == inf) return false;
        hit.t = analytic_t;
        impl_->fill_analytic(hit.object, direction, hit);
        return true;
      }
    } else {
      t = hit.t;  // no convergence (grazing): the tessellated hit stands
    }
    hit.t = t;
    hit.uv = uv;
    hit.object = m.object;
    hit.material = obj.material;
    hit.position = origin + t * direction;
    hit.object_position = o + t * d;
    impl_->fill_analytic(m.object, direction, hit);
  } else if (mesh >= 0) {
    impl_->fill_mesh(impl_->meshes[std::size_t(mesh)], face, b1, b2, hit);
    hit.t = (hit.position - origin).dot(direction);  // from the double-precision point
    const ObjectDesc& obj = impl_->scene.objects[std::size_t(hit.object)];
    hit.object_position =
        (hit.position - obj.translation) * impl_->inverse_linear[std::size_t(hit.object)];
  } else {
    impl_->fill_analytic(hit.object, direction, hit);
  }
  return true;
}

bool World::occluded(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                     double t_max) const {
  SurfaceHit scratch;
  for (const int id : impl_->analytic)
    if (impl_->intersect_analytic(id, origin, direction, t_min, t_max, scratch)) return true;
  if (!impl_->bvh) return false;
  if (impl_->has_patches) return intersect(origin, direction, t_min, t_max, scratch);  // exact
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = float(origin(0)), ray.org_y = float(origin(1)), ray.org_z = float(origin(2));
  ray.dir_x = float(direction(0)), ray.dir_y = float(direction(1)), ray.dir_z = float(direction(2));
  ray.tnear = float(t_min);
  ray.tfar = float(std::min(t_max, double(std::numeric_limits<float>::max())));
  ray.mask = ~0u;
  rtcOccluded1(impl_->bvh, &context, &ray);
  return ray.tfar < 0;
}

Image rasterize(const TextureDesc& t) {
  const int n = t.resolution;
  Image im = make_image(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      // Texel centres in [0,1)², v up (texture.hpp): the pattern is symmetric either way.
      const double u = (x + 0.5) / n * t.squares, v = (n - y - 0.5) / n * t.squares;
      bool a = false;
      if (t.kind == TextureDesc::Kind::checker) {
        a = ((int(std::floor(u)) + int(std::floor(v))) & 1) == 0;
      } else {
        const double fu = u - std::floor(u), fv = v - std::floor(v), hw = t.line_width / 2;
        a = fu < hw || fu > 1 - hw || fv < hw || fv > 1 - hw;
      }
      const Color& c = a ? t.color_a : t.color_b;
      for (int k = 0; k < 3; ++k)
        im.at(x, y, k) = float(c(k));
    }
  return im;
}

namespace {

std::string where(const Scene& s, std::size_t object) {
  const ObjectDesc& o = s.objects[object];
  return s.source + ": objects[" + std::to_string(object) + "]" +
         (o.name.empty() ? "" : " (" + o.name + ")") + ": ";
}

}  // namespace

WorldLoad World::load(const Scene& scene) {
  WorldLoad out;
  auto impl = std::make_unique<Impl>();
  impl->scene = scene;
  impl->materials = scene.materials;
  for (const TextureDesc& t : scene.textures) {
    if (t.kind != TextureDesc::Kind::image) {
      impl->textures.emplace_back(rasterize(t), t.wrap);
      continue;
    }
    ImageLoad img = load_image(t.path, t.transfer);
    if (!img.ok()) {
      if (!t.fallback) {
        out.error = scene.source + ": textures." + t.name + ": " + img.error;
        return out;
      }
      TextureDesc stand_in = t;
      stand_in.kind = *t.fallback;
      impl->warnings.push_back("texture " + t.name + ": " + img.error +
                               " (is assimp-testmodels installed?); using a procedural " +
                               (stand_in.kind == TextureDesc::Kind::checker ? "checker" : "grid"));
      impl->textures.emplace_back(rasterize(stand_in), t.wrap);
      continue;
    }
    impl->textures.emplace_back(std::move(img.image), t.wrap);
  }

  std::vector<MeshData> meshes;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectDesc& obj = scene.objects[k];
    impl->inverse_linear.push_back(obj.linear.inverse());
    if (obj.kind == ObjectDesc::Kind::bilinear_patch ||
        obj.kind == ObjectDesc::Kind::bezier_patch) {
      // A fine tessellation for Embree: its hits start the exact Newton refinement.
      TessellateOptions open;
      open.periodic_u = false;
      const Mesh grid = obj.kind == ObjectDesc::Kind::bilinear_patch
                            ? tessellate(bilinear_of(obj), 16, 16, open)
                            : tessellate(bezier_of(obj), 48, 48, open);
      MeshData m;
      m.object = int(k);
      m.patch = true;
      for (const Vec3<double>& p : grid.positions)
        m.p.push_back(p * obj.linear + obj.translation);
      m.uv = grid.uvs;
      m.tri = grid.triangles;
      meshes.push_back(std::move(m));
      impl->has_patches = true;
      continue;
    }
    if (obj.kind != ObjectDesc::Kind::mesh) {
      impl->analytic.push_back(int(k));
      continue;
    }
    if (obj.optional && !std::filesystem::exists(obj.path)) {
      impl->warnings.push_back("object " + (obj.name.empty() ? std::to_string(k) : obj.name) +
                               ": " + obj.path +
                               " not found (is assimp-testmodels installed?); left out");
      continue;
    }
    MeshLoad ml = load_mesh(obj.path);
    if (!ml.ok()) {
      out.error = where(scene, k) + ml.error;
      return out;
    }
    const Mesh& mesh = ml.mesh;
    MeshData m;
    m.object = int(k);
    const Mat3<double> normal_map = impl->inverse_linear.back().transpose();
    for (const auto& p : mesh.positions)
      m.p.push_back(p * obj.linear + obj.translation);
    for (const auto& n : mesh.normals)
      m.n.push_back((n * normal_map).normalized());
    m.uv = mesh.uvs;
    m.tri = mesh.triangles;
    Mesh world_mesh = mesh;
    world_mesh.positions = m.p;
    world_mesh.normals = m.n;
    if (!mesh.uvs.empty()) m.vertex_tangents = vertex_tangents(world_mesh);
    // File materials: one renderer material per textured MTL material.
    std::vector<int> file_material(mesh.materials.size(), obj.material);
    if (obj.file_materials) {
      for (std::size_t f = 0; f < mesh.materials.size(); ++f) {
        const auto& mm = mesh.materials[f];
        if (mm.diffuse_texture.empty()) continue;
        ImageLoad img = load_image(mm.diffuse_texture);
        if (!img.ok()) {
          out.error = where(scene, k) + "material " + mm.name + ": " + img.error;
          return out;
        }
        impl->textures.emplace_back(std::move(img.image), Wrap::repeat);
        MaterialDesc md = scene.materials[std::size_t(obj.material)];
        md.name = (obj.name.empty() ? "mesh" : obj.name) + "/" + mm.name;
        md.texture = int(impl->textures.size()) - 1;
        md.mapping = Mapping::uv;
        md.uv_scale = Vec2<double>(1, 1);
        md.uv_offset = Vec2<double>(0, 0);
        file_material[f] = int(impl->materials.size());
        impl->materials.push_back(md);
      }
    }
    for (std::size_t f = 0; f < m.tri.size(); ++f) {
      const auto& t = m.tri[f];
      const Vec3<double> e1 = m.p[t[1]] - m.p[t[0]], e2 = m.p[t[2]] - m.p[t[0]];
      const Vec3<double> c = e1.cross(e2);
      m.face_normal.push_back(c.norm() > 0 ? Vec3<double>(c.normalized()) : Vec3<double>(0, 0, 1));
      Mat23<double> e;
      e << e1, e2;
      Mat23<double> dn;
      dn << m.n[t[1]] - m.n[t[0]], m.n[t[2]] - m.n[t[0]];
      const Mat2<double> eet = e * e.transpose();
      const double det = eet.determinant();
      m.face_dndx.push_back(det > 0 ? Mat3<double>(e.transpose() * (eet.inverse() * dn))
                                    : Mat3<double>::Zero());
      FaceTangents ft;
      if (!m.uv.empty()) {
        const Vec3<double> p3[3] = {m.p[t[0]], m.p[t[1]], m.p[t[2]]};
        const Vec2<double> uv3[3] = {m.uv[t[0]], m.uv[t[1]], m.uv[t[2]]};
        ft = face_tangents(p3, uv3);
      } else {
        ft.status = Status::no_derivatives;
      }
      m.face_tangents.push_back(ft.dpduv);
      m.face_tangents_ok.push_back(ft.status == Status::ok);
      const int fm = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
      m.face_material.push_back(fm >= 0 ? file_material[std::size_t(fm)] : obj.material);
    }
    meshes.push_back(std::move(m));
  }

  if (!meshes.empty()) {
    impl->device = rtcNewDevice(nullptr);
    if (!impl->device) {
      out.error = "embree: cannot create a device (error " +
                  std::to_string(int(rtcGetDeviceError(nullptr))) + ")";
      return out;
    }
    impl->bvh = rtcNewScene(impl->device);
    for (const MeshData& m : meshes) {
      RTCGeometry g = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.p.size()));
      auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.tri.size()));
      if (!vb || !ib) {
        rtcReleaseGeometry(g);
        out.error = "embree: cannot allocate geometry buffers";
        return out;
      }
      for (std::size_t v = 0; v < m.p.size(); ++v)
        for (int c = 0; c < 3; ++c)
          vb[3 * v + std::size_t(c)] = float(m.p[v](c));
      for (std::size_t f = 0; f < m.tri.size(); ++f)
        for (int c = 0; c < 3; ++c)
          ib[3 * f + std::size_t(c)] = unsigned(m.tri[f][std::size_t(c)]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(impl->bvh, g);  // ids 0, 1, … in order: the index into meshes
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(impl->bvh);
    if (const RTCError e = rtcGetDeviceError(impl->device); e != RTC_ERROR_NONE) {
      out.error = "embree: error " + std::to_string(int(e)) + " while building the BVH";
      return out;
    }
    impl->meshes = std::move(meshes);
  }
  out.world.reset(new World(std::move(impl)));
  return out;
}

}  // namespace dgtex::render
