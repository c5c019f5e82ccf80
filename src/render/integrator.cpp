#include "integrator.hpp"

#include <numbers>

#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/math/orthonormal_frame.hpp"
#include "dgtex/shading/glossy_brdf.hpp"
#include "dgtex/shading/specular_aa.hpp"
#include "dgtex/texture/solid_texture.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"
#include "dgtex/wavefront/wavefront_tracing.hpp"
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

/// The power heuristic (Veach): the weight of a strategy with density a against one with b.
double mis_weight(double a, double b) {
  return a * a / (a * a + b * b);
}

/// GGX's α below which a glossy lobe is too sharp to sample and evaluate in double without
/// overflowing D (a near-mirror; roughness 0.03).
constexpr double kMinAlpha = 1e-3;

/// Two unit vectors completing unit d to an orthonormal frame (rows).
Mat23<double> perpendicular_pair(const Vec3<double>& d) {
  Vec3<double> e1, e2;
  orthonormal_frame<double>(d, e1, e2);
  Mat23<double> m;
  m << e1, e2;
  return m;
}

}  // namespace

double Sampler::next() {
  return unit_interval(hash32(seed_ ^ hash32(++count_ * 0x9e3779b9U)));
}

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

RayDifferentials<double> Integrator::reflect_bundle(const RayDifferentials<double>& at,
                                                    const Interface<double>& s) const {
  return scene_.render.footprint == FootprintModel::wavefront ? reflect_by_wavefront(at, s)
                                                              : reflect(at, s);
}

RayDifferentials<double> Integrator::refract_bundle(const RayDifferentials<double>& at,
                                                    const Interface<double>& s, double eta_i,
                                                    double eta_t) const {
  return scene_.render.footprint == FootprintModel::wavefront
             ? refract_by_wavefront(at, s, eta_i, eta_t)
             : refract(at, s, eta_i, eta_t);
}

RayDifferentials<double> Integrator::footprint_ray(const PathRay& at, const Vec3<double>& x) const {
  switch (scene_.render.footprint) {
    case FootprintModel::differentials:
    case FootprintModel::wavefront:  // (the bundle's events took §12's law)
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

Mat23<double> Integrator::direction_footprint(const PathRay& path) const {
  const Vec3<double>& d = path.ray.direction;
  switch (scene_.render.footprint) {
    case FootprintModel::differentials:
    case FootprintModel::wavefront:
      return path.ray.valid() ? path.ray.ddirection_dij : Mat23<double>::Zero();
    case FootprintModel::cone:
    case FootprintModel::aniso_cone:
      return path.cone.valid() ? Mat23<double>(path.cone.spread * perpendicular_pair(d))
                               : Mat23<double>::Zero();
    case FootprintModel::camera:  // the camera's own pixel spread, whatever the path
      return camera_cone_.spread * path.subpixel * perpendicular_pair(d);
  }
  return Mat23<double>::Zero();
}

Color Integrator::miss(const PathRay& path) const {
  const Environment* env = world_.environment();
  if (!env) return scene_.render.background;
  const Vec3<double>& d = path.ray.direction;
  if (path.bsdf_pdf != 0) {  // drawn from a BRDF: the texel (what sampling the map returns)
    const Color l = env->radiance(d);
    return path.bsdf_pdf > 0 && scene_.environment->samples > 0
               ? Color(l * mis_weight(path.bsdf_pdf, env->pdf(d)))
               : l;
  }
  return env->lookup(d, direction_footprint(path), scene_.render.filter);
}

Color Integrator::radiance(const PathRay& path, int depth, double weight, Sampler& rng,
                           PathAov* aov) const {
  const RayDifferentials<double>& ray = path.ray;
  SurfaceHit hit;
  const double t_min = depth == 0 ? 0 : epsilon(ray.origin);
  if (!world_.intersect(ray.origin, ray.direction, t_min, inf, hit)) return miss(path);
  if (aov && depth == 0) {
    aov->primary = true;
    aov->normal = hit.shading_normal;
    aov->depth = hit.t;
    aov->gaussian = hit.surface.gaussian_curvature;
    aov->mean = hit.surface.mean_curvature;
  }
  const MaterialDesc& m = world_.materials()[std::size_t(hit.material)];
  const PathRay at_path{advance(ray, hit.t), transfer(path.cone, hit.t), path.subpixel,
                        path.bsdf_pdf};
  const RayDifferentials<double>& at = at_path.ray;
  if (m.kind == MaterialDesc::Kind::diffuse || m.kind == MaterialDesc::Kind::glossy)
    return shade_surface(hit, at_path, m, depth, weight, rng, aov);
  // Past a specular event a BRDF-drawn ray is out of environment sampling's reach.
  const double onward_pdf = path.bsdf_pdf != 0 ? -1.0 : 0.0;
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
    return PathRay{onward(s, x, reflect_direction(d, n), [&] { return reflect_bundle(at, s); }),
                   reflect(at_path.cone, s, d), path.subpixel, onward_pdf};
  };
  if (m.kind == MaterialDesc::Kind::mirror) {
    const double w = weight * m.color.maxCoeff();
    return m.color.cwiseProduct(radiance(reflected(), depth + 1, w, rng, aov));
  }
  // Glass: closed shapes have outward geometric normals, so d·n says which side we are on.
  const bool entering = d.dot(hit.geometric_normal) < 0;
  const double eta_i = entering ? 1 : m.ior, eta_t = entering ? m.ior : 1;
  const Refraction<double> rf = refract_direction(d, n, eta_i, eta_t);
  const double f = rf.valid ? fresnel(rf.cos_i, rf.cos_t, eta_i, eta_t) : 1;
  Color c = Color::Zero();
  if (!rf.valid || weight * f > 1e-3)
    c += f * radiance(reflected(), depth + 1, weight * f, rng, rf.valid ? nullptr : aov);
  if (rf.valid) {
    const PathRay r{onward(s, x, rf.direction, [&] { return refract_bundle(at, s, eta_i, eta_t); }),
                    refract(at_path.cone, s, d, eta_i, eta_t), path.subpixel, onward_pdf};
    c += (1 - f) * radiance(r, depth + 1, weight * (1 - f), rng, aov);
  }
  return m.color.cwiseProduct(c);
}

Color Integrator::shade_surface(const SurfaceHit& hit, const PathRay& at_path,
                                const MaterialDesc& m, int depth, double weight, Sampler& rng,
                                PathAov* aov) const {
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
    // A UDIM set's (u, v) pick its tile: not reduced into one period when any of the
    // material's textures is one.
    bool reduce = tex != nullptr;
    for (const int t : {m.texture, m.bump, m.normal_map, m.roughness_texture, m.metallic_texture})
      if (t >= 0 && world_.texture(t).storage() == Texture::Storage::udim) reduce = false;
    tc = texture_coords(hit, at, m, object_from_world, reduce ? &wrap : nullptr);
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
  const Vec3<double>& d = at_path.ray.direction;
  const bool back = d.dot(hit.geometric_normal) > 0;
  const Vec3<double> ng = back ? Vec3<double>(-hit.geometric_normal) : hit.geometric_normal;
  Vec3<double> n = back ? Vec3<double>(-hit.shading_normal) : hit.shading_normal;
  Mat3<double> map_spread = Mat3<double>::Zero();  // the normal map's own, from its moments
  if (m.mapping != Mapping::solid)
    n = perturbed_normal(world_, hit, tc, m, options, n, &map_spread);
  const Vec3<double> origin = x + epsilon(x) * ng;

  // The glossy lobe: roughness and metallic (× their textures over the same footprint), in a
  // frame about the shading normal whose tangent follows the surface's first tangent.
  const bool glossy = m.kind == MaterialDesc::Kind::glossy;
  GlossyBrdf brdf;
  Mat23<double> frame = perpendicular_pair(n);
  if (glossy) {
    const Vec3<double> t0 = hit.shading_tangents.row(0) - hit.shading_tangents.row(0).dot(n) * n;
    if (t0.norm() > 1e-12 * (1 + hit.shading_tangents.row(0).norm())) {
      frame.row(0) = t0.normalized();
      frame.row(1) = n.cross(Vec3<double>(frame.row(0)));
    }
    Vec2<double> r = m.roughness;
    brdf.metallic = m.metallic;
    const auto channel0 = [&](int t) {
      const Texture& tt = world_.texture(t);
      return double(lookup(tt, tc.uv, tc.j, options).value(0));
    };
    if (m.roughness_texture >= 0 && m.mapping != Mapping::solid)
      r *= std::clamp(channel0(m.roughness_texture), 0.0, 1.0);
    if (m.metallic_texture >= 0 && m.mapping != Mapping::solid)
      brdf.metallic *= std::clamp(channel0(m.metallic_texture), 0.0, 1.0);
    brdf.base_color = albedo;
    brdf.alpha = {std::max(kMinAlpha, r(0) * r(0)), std::max(kMinAlpha, r(1) * r(1))};
    if (scene_.render.specular_aa) {
      // The normal's spread over the pixel: the shape operator W = ∂n/∂x times the footprint
      // on the surface (the model's: §12's after mirrors and glass), under the pixel filter's
      // variance (EWA's σ, the box pixel's 1/12 by default); plus the normal map's own.
      Mat2<double> sigma = frame * map_spread * frame.transpose();
      if (hit.surface.valid()) {
        const SlidDifferentials<double> sl = slide_ray_onto_surface(at, x, hit.surface.normal);
        if (sl.valid()) {
          const Mat23<double> dn_dij = sl.dx_dij * normal_gradient(hit.surface);
          const double var = double(options.ewa_sigma) * options.ewa_sigma;
          sigma += normal_covariance(dn_dij, frame, var);
        }
      }
      const WidenedRoughness<double> w = widen_roughness(brdf.alpha, frame, sigma);
      // The widened lobe keeps the original's albedo: a wider GGX lobe loses more energy to
      // (unmodelled) multiple scattering, which would darken highlights instead of widening
      // them. (Isotropic albedo at the geometric mean α.)
      const double mu = std::clamp(n.dot(-d), 0.0, 1.0);
      const double before = ggx_albedo(mu, std::sqrt(brdf.alpha.x * brdf.alpha.y));
      const double after = ggx_albedo(mu, std::sqrt(w.alpha.x * w.alpha.y));
      if (after > 0) brdf.specular_scale = std::clamp(before / after, 1.0, 4.0);
      brdf.alpha = w.alpha;
      frame = w.frame;
    }
  }
  const auto local = [&](const Vec3<double>& w) {
    return Vec3<double>(w.dot(frame.row(0)), w.dot(frame.row(1)), w.dot(n));
  };
  const Vec3<double> wo = local(-d);
  // f·cos θ towards world direction wi (diffuse: albedo cos/π).
  const auto eval_cos = [&](const Vec3<double>& wi) -> Color {
    if (glossy) return brdf.eval_cos(wo, local(wi));
    return albedo * (std::max(0.0, n.dot(wi)) / std::numbers::pi);
  };
  const auto bsdf_pdf = [&](const Vec3<double>& wi) {
    return glossy ? brdf.pdf(wo, local(wi)) : std::max(0.0, n.dot(wi)) / std::numbers::pi;
  };

  // Point and directional lights; a light's intensity is the radiance of a white diffuse
  // surface facing it (E/π), so a glossy surface reflects π f cos θ times it. The ambient term:
  // the albedo (glossy: its normal-incidence reflectance) times the ambient radiance.
  Color light = scene_.render.ambient;
  Color specular = Color::Zero();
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
    if (glossy)
      specular += (l.intensity * falloff * std::numbers::pi) * l.color.cwiseProduct(eval_cos(dir));
    else
      light += (l.intensity * falloff * cos_n) * l.color;
  }
  Color c = glossy ? Color(specular + brdf.ambient_reflectance().cwiseProduct(light))
                   : Color(albedo.cwiseProduct(light));

  const Environment* env = world_.environment();
  const int samples = env ? scene_.environment->samples : 0;
  if (glossy && env && samples == 0) {
    // The map is not sampled as a light: the surface reflects it by one lookup along the
    // mirror direction (without shadowing), over the reflected wavefront's footprint (§12:
    // the surface's curvature spreads it) widened by the lobe — a reflected direction varies
    // twice the microfacet slope, 2α² rad² per axis on average — and weighted by Schlick's
    // Fresnel at the view angle.
    const Vec3<double> r = reflect_direction(d, n);
    const Interface<double> s = hit.interface(d);
    Mat23<double> dr = Mat23<double>::Zero();
    if (s.valid()) {
      const PathRay reflected{reflect_bundle(at_path.ray, s), reflect(at_path.cone, s, d),
                              at_path.subpixel};
      const FootprintModel model = scene_.render.footprint;
      if (reflected.ray.valid() ||
          (model != FootprintModel::differentials && model != FootprintModel::wavefront))
        dr = direction_footprint(reflected);
    }
    const double pixel_variance = double(options.ewa_sigma) * options.ewa_sigma;
    const Mat23<double> wide = widened_direction_footprint(
        dr, r, brdf.alpha.x * brdf.alpha.x + brdf.alpha.y * brdf.alpha.y, pixel_variance);
    const Color l = env->lookup(r, wide, options);
    const double cos_o = std::clamp(n.dot(-d), 0.0, 1.0);
    const Vec3<double> f0 = brdf.f0();
    for (int k = 0; k < 3; ++k)
      c(k) += schlick_fresnel(f0(k), cos_o) * l(k);  // (the lobe's own albedo: not applied)
  }

  // The environment as a light: per sample one direction from the map and one from the BRDF,
  // weighted by the power heuristic. A glossy surface's BRDF direction is traced on (it sees
  // the objects it reflects, lit directly) unless this path was itself drawn from a BRDF;
  // otherwise it is a shadow ray to the map.
  for (int k = 0; k < samples; ++k) {
    const Environment::Sample es = env->sample(Vec2<double>(rng.next(), rng.next()));
    if (es.pdf > 0 && ng.dot(es.direction) > 0) {
      const Color f = eval_cos(es.direction);
      if (f.maxCoeff() > 0 && !world_.occluded(origin, es.direction, 0, inf))
        c += f.cwiseProduct(es.radiance) *
             (mis_weight(es.pdf, bsdf_pdf(es.direction)) / (es.pdf * samples));
    }
    const double u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
    Vec3<double> wi;
    Color throughput;
    double p;
    if (glossy) {
      const GlossyBrdf::Sample bs = brdf.sample(wo, Vec3<double>(u0, u1, u2));
      wi = bs.wi(0) * frame.row(0) + bs.wi(1) * frame.row(1) + bs.wi(2) * n;
      throughput = bs.weight, p = bs.pdf;
    } else {
      const Vec3<double> l = cosine_direction(u1, u2);  // in the frame (t, b, n)
      wi = l(0) * frame.row(0) + l(1) * frame.row(1) + l(2) * n;
      throughput = albedo, p = bsdf_pdf(wi);
    }
    if (!(p > 0) || ng.dot(wi) <= 0) continue;
    if (glossy && at_path.bsdf_pdf == 0 && depth < scene_.render.max_depth) {  // once a path
      PathRay r{without_derivatives(origin, wi, Status::ok), RayCone<double>{}, at_path.subpixel,
                p};
      r.cone.status = Status::no_derivatives;
      const double w = weight * throughput.maxCoeff() / samples;
      if (w > 1e-4) c += throughput.cwiseProduct(radiance(r, depth + 1, w, rng, nullptr)) / samples;
    } else if (!world_.occluded(origin, wi, 0, inf)) {
      c += throughput.cwiseProduct(env->radiance(wi)) * (mis_weight(p, env->pdf(wi)) / samples);
    }
  }
  return c;
}

}  // namespace dgtex::render::detail
