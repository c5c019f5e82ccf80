#include "integrator.hpp"

#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/texture/solid_texture.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "normal_perturbation.hpp"
#include "texture_coords.hpp"

namespace dgtex::render::detail {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

RayDifferentials<double> without_derivatives(const Vec3<double>& o, const Vec3<double>& d,
                                             Status why) {
  RayDifferentials<double> r;
  r.origin = o;
  r.direction = d.normalized();
  r.status = why == Status::ok ? Status::no_derivatives : why;
  return r;
}

/// Unpolarized dielectric Fresnel reflectance (cos θ_i, cos θ_t > 0).
double fresnel(double cos_i, double cos_t, double eta_i, double eta_t) {
  const double rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
  const double rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
  return (rs * rs + rp * rp) / 2;
}

/// The ray leaving a specular event at `s`: `event()`'s, with its differentials — or, where the
/// surface has no W (a pole) or the event fails (focus, grazing), the ray from `x` along
/// `direction` without them, saying why.
template <class Event>
RayDifferentials<double> onward(const Interface<double>& s, const Vec3<double>& x,
                                const Vec3<double>& direction, Event&& event) {
  Status why = s.status;
  if (s.valid()) {
    const RayDifferentials<double> r = event();
    if (r.valid()) return r;
    why = r.status;
  }
  return without_derivatives(x, direction, why);
}

double epsilon(const Vec3<double>& p) {
  return 1e-4 * (1 + p.cwiseAbs().maxCoeff());
}

}  // namespace

Integrator::Integrator(const World& world, const Camera<double>& camera)
    : world_(world), scene_(world.scene()), camera_(camera), camera_cone_(camera_ray_cone(camera)) {
  const RayDifferentials<double> centre =
      camera_ray_differentials(camera, Vec2<double>(camera.width / 2.0, camera.height / 2.0));
  eye_ = centre.origin, forward_ = centre.direction;
}

PathRay Integrator::camera_ray(const Vec2<double>& ij, int n) const {
  PathRay p{camera_ray_differentials(camera_, ij), camera_cone_, 1.0 / n};
  p.ray.dorigin_dij /= n;  // the sample's own sub-pixel footprint
  p.ray.ddirection_dij /= n;
  p.cone.width /= n, p.cone.spread /= n;
  return p;
}

RayDifferentials<double> Integrator::footprint_ray(const PathRay& at, const Vec3<double>& x) const {
  switch (scene_.render.footprint) {
    case FootprintModel::differentials:
      return at.ray;
    case FootprintModel::cone:
    case FootprintModel::aniso_cone:
      return cone_differentials(at.cone, x, at.ray.direction);
    case FootprintModel::camera: {
      // pbrt-v4's Approximate_dp_dxy: the camera's pixel cone at the hit's distance from the
      // eye, along the line of sight from the eye (orthographic: along the view), whatever
      // path the light took.
      const bool pinhole = scene_.camera.projection == CameraDesc::Projection::perspective;
      const Vec3<double> d = pinhole ? Vec3<double>((x - eye_).normalized()) : forward_;
      const double t = pinhole ? (x - eye_).norm() : 0.0;
      RayCone<double> c = transfer(camera_cone_, t);
      c.width *= at.subpixel, c.spread *= at.subpixel;
      return cone_differentials(c, x, d);
    }
  }
  return at.ray;
}

Color Integrator::radiance(const PathRay& path, int depth, double weight, PathAov* aov) const {
  const RayDifferentials<double>& ray = path.ray;
  SurfaceHit hit;
  const double t_min = depth == 0 ? 0 : epsilon(ray.origin);
  if (!world_.intersect(ray.origin, ray.direction, t_min, inf, hit))
    return scene_.render.background;
  if (aov && depth == 0) {
    aov->primary = true;
    aov->normal = hit.shading_normal;
    aov->depth = hit.t;
    aov->gaussian = hit.surface.gaussian_curvature;
    aov->mean = hit.surface.mean_curvature;
  }
  const MaterialDesc& m = world_.materials()[std::size_t(hit.material)];
  const PathRay at_path{advance(ray, hit.t), transfer(path.cone, hit.t), path.subpixel};
  const RayDifferentials<double>& at = at_path.ray;
  if (m.kind == MaterialDesc::Kind::diffuse) return shade_diffuse(hit, at_path, m, aov);
  if (depth >= scene_.render.max_depth) return Color::Zero();
  const Vec3<double>& d = ray.direction;
  // The interface faces the ray (§12); where the surface has no W (a pole) the ray goes on
  // without differentials, along the shading normal turned the same way.
  const Interface<double> s = hit.interface(d);
  const Vec3<double> n = s.valid()                       ? s.normal
                         : d.dot(hit.shading_normal) > 0 ? Vec3<double>(-hit.shading_normal)
                                                         : hit.shading_normal;
  const Vec3<double>& x = hit.surface.position;
  const auto reflected = [&]() {
    return PathRay{onward(s, x, reflect_direction(d, n), [&] { return reflect(at, s); }),
                   reflect(at_path.cone, s, d), path.subpixel};
  };
  if (m.kind == MaterialDesc::Kind::mirror) {
    const double w = weight * m.color.maxCoeff();
    return m.color.cwiseProduct(radiance(reflected(), depth + 1, w, aov));
  }
  // Glass: closed shapes have outward geometric normals, so d·n says which side we are on.
  const bool entering = d.dot(hit.geometric_normal) < 0;
  const double eta_i = entering ? 1 : m.ior, eta_t = entering ? m.ior : 1;
  const Refraction<double> rf = refract_direction(d, n, eta_i, eta_t);
  const double f = rf.valid ? fresnel(rf.cos_i, rf.cos_t, eta_i, eta_t) : 1;
  Color c = Color::Zero();
  if (!rf.valid || weight * f > 1e-3)
    c += f * radiance(reflected(), depth + 1, weight * f, rf.valid ? nullptr : aov);
  if (rf.valid) {
    const PathRay r{onward(s, x, rf.direction, [&] { return refract(at, s, eta_i, eta_t); }),
                    refract(at_path.cone, s, d, eta_i, eta_t), path.subpixel};
    c += (1 - f) * radiance(r, depth + 1, weight * (1 - f), aov);
  }
  return m.color.cwiseProduct(c);
}

Color Integrator::shade_diffuse(const SurfaceHit& hit, const PathRay& at_path,
                                const MaterialDesc& m, PathAov* aov) const {
  const FilterOptions& options = m.filter ? *m.filter : scene_.render.filter;
  const Texture* tex = m.texture >= 0 ? &world_.texture(m.texture) : nullptr;
  const Mat3<double>& object_from_world = world_.object_from_world(hit.object);
  const Vec3<double>& x = hit.surface.position;
  const RayDifferentials<double> at = footprint_ray(at_path, x);
  Color albedo = m.color;
  double lod = 0;
  TexCoords tc;
  if (m.mapping == Mapping::solid) {
    // §1.13–1.16: the solid checker box-filtered over the 3-D footprint.
    const double s = m.solid_scale;
    const SolidTextureJacobian<double> sj =
        solid_jacobian_at_hit(at, x, hit.geometric_normal, Mat3<double>(object_from_world * s));
    const SolidSample v = filtered_solid_checker(Vec3<double>(hit.object_position * s), sj);
    albedo *= 0.15 + 0.85 * v.value;
  } else {
    const Wrap wrap = tex ? tex->wrap() : Wrap::clamp;
    tc = texture_coords(hit, at, m, object_from_world, tex ? &wrap : nullptr);
    if (scene_.render.footprint == FootprintModel::cone)  // a circle of the ellipse's major axis
      tc.j = isotropic_cone_jacobian(tc.j, at.direction, tc.normal);
    if (tex) {
      const TextureSample ts = lookup(*tex, tc.uv, tc.j, options);
      albedo = albedo.cwiseProduct(rgb(ts, tex->channels()));
      lod = ts.lod;
    }
  }
  if (aov && !aov->textured) {
    aov->textured = true;
    aov->uv = tc.uv;
    aov->footprint = make_footprint(tc.j);
    aov->lod = lod;
  }
  // Two-sided: shade the side the ray arrives from.
  // (The ray's own direction: the camera-only model's footprint looks along the line of sight.)
  const bool back = at_path.ray.direction.dot(hit.geometric_normal) > 0;
  const Vec3<double> ng = back ? Vec3<double>(-hit.geometric_normal) : hit.geometric_normal;
  Vec3<double> n = back ? Vec3<double>(-hit.shading_normal) : hit.shading_normal;
  if (m.mapping != Mapping::solid) n = perturbed_normal(world_, hit, tc, m, options, n);
  Color light = scene_.render.ambient;
  const Vec3<double> origin = x + epsilon(x) * ng;
  for (const LightDesc& l : scene_.lights) {
    Vec3<double> dir;
    double distance = inf, falloff = 1;
    if (l.kind == LightDesc::Kind::directional) {
      dir = -l.direction.normalized();
    } else {
      dir = l.position - x;
      distance = dir.norm();
      if (!(distance > 1e-9)) continue;  // a light on the surface lights nothing
      dir /= distance;
      falloff = 1 / (distance * distance);
    }
    const double cos_n = n.dot(dir);
    if (cos_n <= 0 || ng.dot(dir) <= 0) continue;
    if (world_.occluded(origin, dir, 0, distance)) continue;
    light += (l.intensity * falloff * cos_n) * l.color;
  }
  return albedo.cwiseProduct(light);
}

}  // namespace dgtex::render::detail
