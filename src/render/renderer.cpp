#include "dgtex/render/renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "dgtex/camera/camera.hpp"
#include "dgtex/mapping/functional_maps.hpp"
#include "dgtex/math/norms.hpp"
#include "dgtex/texture/solid_texture.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"

namespace dgtex::render {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int tile = 16;

/// What the AOVs report for one pixel (see Aov).
struct PathAov {
  bool textured = false;  ///< a diffuse surface was reached
  Vec2<double> uv = Vec2<double>::Zero();
  Mat2<double> j = Mat2<double>::Zero();
  bool j_valid = false;
  double lod = 0;
  bool primary = false;  ///< anything was hit
  Vec3<double> normal = Vec3<double>::Zero();
  double depth = inf;
  double gaussian = 0, mean = 0;
};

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

/// A 32-bit integer hash (Wellons' lowbias32) for per-sample jitter: deterministic whatever the
/// thread schedule.
std::uint32_t hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
double unit(std::uint32_t h) {
  return (h >> 8) * (1.0 / 16777216.0);
}

/// Texture coordinates at a diffuse hit: (u,v) as the texture sees them, J = ∂(u,v)/∂(i,j) and
/// the tangents ∂x/∂(u,v) in those coordinates.
struct TexCoords {
  Vec2<double> uv = Vec2<double>::Zero();
  TextureJacobian<double> j;
  Mat23<double> tangents = Mat23<double>::Zero();
  bool has_tangents = false;
};

Camera<double> make_scene_camera(const CameraDesc& c) {
  const Mat4<double> view = *look_at_view(c.eye, c.target, c.up);  // checked by the parser
  const double aspect = double(c.width) / c.height;
  const Mat4<double> projection =
      c.projection == CameraDesc::Projection::perspective
          ? perspective_projection(c.fov_y_degrees * std::numbers::pi / 180, aspect, 0.01, 1e4)
          : orthographic_projection(c.ortho_height * aspect, c.ortho_height, 0.01, 1e4);
  return make_camera<double>(Mat4<double>::Identity(), view, projection,
                             screen_map<double>(c.width, c.height), c.width, c.height);
}

class Tracer {
 public:
  Tracer(const World& world) : world_(world), scene_(world.scene()) {
    for (const ObjectDesc& o : scene_.objects)
      inverse_linear_.push_back(o.linear.inverse());
  }

  Color radiance(const RayDifferentials<double>& ray, int depth, double weight,
                 PathAov* aov) const {
    SurfaceHit hit;
    const double t_min = depth == 0 ? 0 : epsilon(ray.origin);
    if (!world_.intersect(ray.origin, ray.direction, t_min, inf, hit))
      return scene_.render.background;
    if (aov && depth == 0) {
      aov->primary = true;
      aov->normal = hit.shading_normal;
      aov->depth = hit.t;
      aov->gaussian = hit.gaussian_curvature;
      aov->mean = hit.mean_curvature;
    }
    const MaterialDesc& m = world_.materials()[std::size_t(hit.material)];
    const RayDifferentials<double> at = advance(ray, hit.t);
    if (m.kind == MaterialDesc::Kind::diffuse) return shade_diffuse(hit, at, m, aov);
    if (depth >= scene_.render.max_depth) return Color::Zero();
    const Interface<double> s = hit.interface(ray.direction);
    const Vec3<double>& d = ray.direction;
    const auto reflected = [&]() {
      RayDifferentials<double> r = reflect(at, s);
      if (!r.valid())
        r = without_derivatives(hit.position, reflect_direction(d, s.normal), r.status);
      return r;
    };
    if (m.kind == MaterialDesc::Kind::mirror) {
      const double w = weight * m.color.maxCoeff();
      return m.color.cwiseProduct(radiance(reflected(), depth + 1, w, aov));
    }
    // Glass: closed shapes have outward geometric normals, so d·n says which side we are on.
    const bool entering = d.dot(hit.geometric_normal) < 0;
    const double eta_i = entering ? 1 : m.ior, eta_t = entering ? m.ior : 1;
    const Refraction<double> rf = refract_direction(d, s.normal, eta_i, eta_t);
    const double f = rf.valid ? fresnel(rf.cos_i, rf.cos_t, eta_i, eta_t) : 1;
    Color c = Color::Zero();
    if (!rf.valid || weight * f > 1e-3)
      c += f * radiance(reflected(), depth + 1, weight * f, rf.valid ? nullptr : aov);
    if (rf.valid) {
      RayDifferentials<double> r = refract(at, s, eta_i, eta_t);
      if (!r.valid()) r = without_derivatives(hit.position, rf.direction, r.status);
      c += (1 - f) * radiance(r, depth + 1, weight * (1 - f), aov);
    }
    return m.color.cwiseProduct(c);
  }

 private:
  const World& world_;
  const Scene& scene_;
  std::vector<Mat3<double>> inverse_linear_;

  static double epsilon(const Vec3<double>& p) { return 1e-4 * (1 + p.cwiseAbs().maxCoeff()); }

  TexCoords coords(const SurfaceHit& hit, const RayDifferentials<double>& at, const MaterialDesc& m,
                   const Texture* tex) const {
    TexCoords tc;
    bool slid = false;
    const Mat23<double> xh =
        slide_onto_surface(at.dorigin_dij, at.direction, hit.geometric_normal, &slid);
    const bool differentials = at.valid() && slid;
    if (m.mapping == Mapping::uv) {
      tc.uv = hit.uv;
      tc.has_tangents = hit.has_tangents;
      tc.tangents = hit.tangents;
      if (differentials && hit.has_tangents)
        tc.j = jacobian_from_surface_differentials(xh, hit.tangents);
    } else {
      MapSample<double> ms;
      switch (m.mapping) {
        case Mapping::planar:
          ms = planar_map(hit.object_position);
          break;
        case Mapping::cylindrical:
          ms = cylindrical_map(hit.object_position);
          break;
        case Mapping::spherical:
          ms = spherical_map(hit.object_position);
          break;
        default:
          ms = cube_map(hit.object_position);
          break;
      }
      tc.uv = ms.uv;
      if (ms.valid()) {
        // World → object → (u,v): ∂(u,v)/∂x_world = L⁻¹ ∂(u,v)/∂x_object (row convention).
        const Mat32<double> duv_dx = inverse_linear_[std::size_t(hit.object)] * ms.duv_dxyz;
        if (differentials) {
          tc.j.duv_dij = xh * duv_dx;
          tc.j.status = tc.j.duv_dij.allFinite() ? Status::ok : Status::non_finite_result;
        }
        const MapTangents<double> mt = tangents_from_map(duv_dx, hit.shading_normal);
        tc.has_tangents = mt.valid();
        tc.tangents = mt.tangents;
      }
    }
    // (u,v)·scale + offset. Repeating textures are reduced to one period in double precision
    // (an unbounded plane reaches (u,v) where float would have lost whole texels).
    tc.uv = tc.uv.cwiseProduct(m.uv_scale) + m.uv_offset;
    tc.j.duv_dij = tc.j.duv_dij * m.uv_scale.asDiagonal();
    for (int r = 0; r < 2; ++r)
      tc.tangents.row(r) /= m.uv_scale(r);
    if (tex && (tex->wrap() == Wrap::repeat || tex->wrap() == Wrap::mirror)) {
      const double period = tex->wrap() == Wrap::repeat ? 1 : 2;
      for (int k = 0; k < 2; ++k)
        tc.uv(k) -= period * std::floor(tc.uv(k) / period);
    }
    return tc;
  }

  const FilterOptions& filter(const MaterialDesc& m) const {
    return m.filter ? *m.filter : scene_.render.filter;
  }

  TextureSample lookup(const Texture& t, const Vec2<double>& uv, const TextureJacobian<double>& j,
                       const MaterialDesc& m) const {
    return t.sample(uv.cast<float>(), j.cast<float>(), filter(m));
  }

  static Color rgb(const TextureSample& s, int channels) {
    if (channels <= 2) return Color::Constant(s.value(0));
    return Color(s.value(0), s.value(1), s.value(2));
  }

  /// The shading normal after the material's bump or normal map (§2 tangent frame).
  Vec3<double> perturbed_normal(const SurfaceHit& hit, const TexCoords& tc, const MaterialDesc& m,
                                const Vec3<double>& n) const {
    if (!tc.has_tangents) return n;
    const Vec3<double> xu = tc.tangents.row(0), xv = tc.tangents.row(1);
    const double area = xu.cross(xv).norm();
    if (m.bump >= 0 && area > 0) {
      // Blinn: p′ = p + h n ⇒ n′ ∝ n + (h_u (n × x_v) + h_v (x_u × n)) / |x_u × x_v|, with the
      // derivatives of the *filtered* height over the footprint (so bumps do not alias).
      const Texture& t = world_.texture(m.bump);
      const Level0 l = level0(t);
      double step[2] = {0.5 / l.width, 0.5 / l.height};
      if (tc.j.valid())
        for (int k = 0; k < 2; ++k)
          step[k] = std::max(step[k], tc.j.duv_dij.col(k).norm());
      double dh[2];
      for (int k = 0; k < 2; ++k) {
        Vec2<double> e = Vec2<double>::Zero();
        e(k) = step[k];
        const double hp = luminance(rgb(lookup(t, tc.uv + e, tc.j, m), t.channels()));
        const double hm = luminance(rgb(lookup(t, tc.uv - e, tc.j, m), t.channels()));
        dh[k] = m.bump_scale * (hp - hm) / (2 * step[k]);
      }
      const Vec3<double> np = n + (dh[0] * n.cross(xv) + dh[1] * xu.cross(n)) / area;
      return np.norm() > 0 ? Vec3<double>(np.normalized()) : n;
    }
    if (m.normal_map >= 0) {
      const Texture& t = world_.texture(m.normal_map);
      const Color c = rgb(lookup(t, tc.uv, tc.j, m), t.channels()) * 2 - Color::Ones();
      const Mat23<double>& frame = m.mapping == Mapping::uv ? hit.shading_tangents : tc.tangents;
      Vec3<double> tu = frame.row(0) - frame.row(0).dot(n) * n;
      if (!(tu.norm() > 0)) return n;
      tu.normalize();
      const double sign = xu.cross(xv).dot(n) < 0 ? -1 : 1;  // mirrored UVs
      const Vec3<double> tv = sign * n.cross(tu);
      const Vec3<double> np = c(0) * tu + c(1) * tv + c(2) * n;
      return np.norm() > 0 ? Vec3<double>(np.normalized()) : n;
    }
    return n;
  }

  struct Level0 {
    int width, height;
  };
  static Level0 level0(const Texture& t) { return {t.level(0).width, t.level(0).height}; }
  static double luminance(const Color& c) { return 0.2126 * c(0) + 0.7152 * c(1) + 0.0722 * c(2); }

  Color shade_diffuse(const SurfaceHit& hit, const RayDifferentials<double>& at,
                      const MaterialDesc& m, PathAov* aov) const {
    const Texture* tex = m.texture >= 0 ? &world_.texture(m.texture) : nullptr;
    Color albedo = m.color;
    double lod = 0;
    TexCoords tc;
    if (m.mapping == Mapping::solid) {
      // §1.13–1.16: the solid checker box-filtered over the 3-D footprint.
      const double s = m.solid_scale;
      const Vec3<double> uvw = hit.object_position * s;
      bool slid = false;
      const Mat23<double> xh =
          slide_onto_surface(at.dorigin_dij, at.direction, hit.geometric_normal, &slid);
      SolidTextureJacobian<double> sj;
      if (at.valid() && slid) {
        sj.duvw_dij = xh * inverse_linear_[std::size_t(hit.object)] * s;
        sj.status = Status::ok;
      }
      const SolidSample v = filtered_solid_checker(uvw, sj);
      albedo *= 0.15 + 0.85 * v.value;
    } else {
      tc = coords(hit, at, m, tex);
      if (tex) {
        const TextureSample ts = lookup(*tex, tc.uv, tc.j, m);
        albedo = albedo.cwiseProduct(rgb(ts, tex->channels()));
        lod = ts.lod;
      }
    }
    if (aov && !aov->textured) {
      aov->textured = true;
      aov->uv = tc.uv;
      aov->j = tc.j.duv_dij;
      aov->j_valid = tc.j.valid();
      aov->lod = lod;
    }
    // Two-sided: shade the side the ray arrives from.
    const bool back = at.direction.dot(hit.geometric_normal) > 0;
    const Vec3<double> ng = back ? Vec3<double>(-hit.geometric_normal) : hit.geometric_normal;
    Vec3<double> n = back ? Vec3<double>(-hit.shading_normal) : hit.shading_normal;
    if (m.mapping != Mapping::solid) n = perturbed_normal(hit, tc, m, n);
    Color light = scene_.render.ambient;
    const Vec3<double> origin = hit.position + epsilon(hit.position) * ng;
    for (const LightDesc& l : scene_.lights) {
      Vec3<double> dir;
      double distance = inf, falloff = 1;
      if (l.kind == LightDesc::Kind::directional) {
        dir = -l.direction.normalized();
      } else {
        dir = l.position - hit.position;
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
};

void write_aov(const PathAov& a, const std::vector<Aov>& aovs, float* out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const Aov which : aovs) {
    switch (which) {
      case Aov::uv:
        *out++ = a.textured ? float(a.uv(0)) : nan;
        *out++ = a.textured ? float(a.uv(1)) : nan;
        break;
      case Aov::jacobian:
        for (int r = 0; r < 2; ++r)
          for (int c = 0; c < 2; ++c)
            *out++ = a.j_valid ? float(a.j(r, c)) : nan;
        break;
      case Aov::sigma: {
        const SingularValues<double> sv =
            a.j_valid ? singular_values(a.j) : SingularValues<double>{nan, nan};
        *out++ = float(sv.sigma1);
        *out++ = float(sv.sigma2);
        break;
      }
      case Aov::lod:
        *out++ = a.textured ? float(a.lod) : nan;
        break;
      case Aov::normal:
        for (int k = 0; k < 3; ++k)
          *out++ = a.primary ? float(a.normal(k)) : 0.0f;
        break;
      case Aov::depth:
        *out++ = float(a.depth);
        break;
      case Aov::curvature:
        *out++ = a.primary ? float(a.gaussian) : 0.0f;
        *out++ = a.primary ? float(a.mean) : 0.0f;
        break;
    }
  }
}

}  // namespace

std::optional<Aov> parse_aov(std::string_view name) {
  static const std::pair<std::string_view, Aov> names[] = {{"uv", Aov::uv},
                                                           {"jacobian", Aov::jacobian},
                                                           {"sigma", Aov::sigma},
                                                           {"lod", Aov::lod},
                                                           {"normal", Aov::normal},
                                                           {"depth", Aov::depth},
                                                           {"curvature", Aov::curvature}};
  for (const auto& [n, a] : names)
    if (n == name) return a;
  return std::nullopt;
}

std::vector<std::string> aov_channels(Aov aov) {
  switch (aov) {
    case Aov::uv:
      return {"uv.u", "uv.v"};
    case Aov::jacobian:
      return {"jacobian.dudi", "jacobian.dvdi", "jacobian.dudj", "jacobian.dvdj"};
    case Aov::sigma:
      return {"sigma.1", "sigma.2"};
    case Aov::lod:
      return {"lod"};
    case Aov::normal:
      return {"N.x", "N.y", "N.z"};
    case Aov::depth:
      return {"Z"};
    case Aov::curvature:
      return {"curvature.K", "curvature.H"};
  }
  return {};
}

Frame render_frame(const World& world, const RenderSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const Scene& scene = world.scene();
  const int w = scene.camera.width, h = scene.camera.height;
  const Camera<double> camera = make_scene_camera(scene.camera);
  const Tracer tracer(world);
  const int n = int(std::ceil(std::sqrt(double(scene.render.spp)) - 1e-9));
  Frame frame;
  frame.color = make_image(w, h, 3);
  std::vector<std::string> channels;
  for (const Aov a : settings.aovs)
    for (const std::string& c : aov_channels(a))
      channels.push_back(c);
  if (!channels.empty()) {
    // Any number of channels (make_image is for textures, 1–4).
    frame.aovs = Image{w, h, int(channels.size()),
                       std::vector<float>(std::size_t(w) * h * channels.size()), channels};
  }
  const std::array<int, 4> window = settings.window.value_or(std::array<int, 4>{0, 0, w, h});
  const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
  std::atomic<int> done{0}, shown{-1};
  std::mutex report;
  bool reported = false;
  const auto render_tile = [&](int index) {
    const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
    for (int y = std::max(y0, window[1]); y < std::min({y0 + tile, h, window[3]}); ++y)
      for (int x = std::max(x0, window[0]); x < std::min({x0 + tile, w, window[2]}); ++x) {
        Color sum = Color::Zero();
        PathAov aov;
        PathAov* want = channels.empty() ? nullptr : &aov;
        for (int s = 0; s < n * n; ++s) {
          Vec2<double> ij = pixel_center<double>(x, y);
          if (n > 1) {
            const std::uint32_t seed =
                hash(std::uint32_t(y * w + x) * 0x9e3779b9U + std::uint32_t(s));
            ij = Vec2<double>(x + (s % n + unit(seed)) / n, y + (s / n + unit(hash(seed))) / n);
          }
          RayDifferentials<double> ray = camera_ray_differentials(camera, ij);
          ray.dorigin_dij /= n;  // the sample's own sub-pixel footprint
          ray.ddirection_dij /= n;
          sum += ray.valid() ? tracer.radiance(ray, 0, 1, n == 1 ? want : nullptr)
                             : scene.render.background;
        }
        if (want && n > 1) {
          const RayDifferentials<double> centre =
              camera_ray_differentials(camera, pixel_center<double>(x, y));
          if (centre.valid()) tracer.radiance(centre, 0, 1, want);
        }
        const Color c = sum / double(n * n);
        for (int k = 0; k < 3; ++k)
          frame.color.at(x, y, k) = float(c(k));
        if (want)
          write_aov(aov, settings.aovs,
                    &frame.aovs.texels[(std::size_t(y) * w + x) * channels.size()]);
      }
    const int finished = ++done;
    if (!settings.progress) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int percent = 100 * finished / (tiles_x * tiles_y);
    if (elapsed < 1 || percent <= shown.load() || !report.try_lock()) return;
    if (percent > shown.load()) {  // once per percent
      shown = percent;
      std::fprintf(stderr, "\rdgtex render: %3d%%", percent);
      reported = true;
    }
    report.unlock();
  };
  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int i = r.begin(); i != r.end(); ++i)
                          render_tile(i);
                      });
  });
  frame.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (reported) std::fprintf(stderr, "\rdgtex render: 100%% (%.1f s)\n", frame.seconds);
  return frame;
}

std::string save_frame(const Frame& frame, const std::string& path) {
  const bool exr = path.ends_with(".exr");
  if (!exr && !frame.aovs.empty()) return path + ": AOVs need an .exr output";
  if (!exr || frame.aovs.empty()) {
    Image color = frame.color;
    if (exr) color.channel_names = {"R", "G", "B"};
    return save_image(color, path);
  }
  const int channels = 3 + frame.aovs.channels;
  Image all{frame.color.width,
            frame.color.height,
            channels,
            std::vector<float>(std::size_t(frame.color.width) * frame.color.height * channels),
            {"R", "G", "B"}};
  all.channel_names.insert(all.channel_names.end(), frame.aovs.channel_names.begin(),
                           frame.aovs.channel_names.end());
  const std::size_t pixels = std::size_t(all.width) * all.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c)
      all.texels[p * all.channels + c] = frame.color.texels[p * 3 + c];
    for (int c = 0; c < frame.aovs.channels; ++c)
      all.texels[p * all.channels + 3 + c] = frame.aovs.texels[p * frame.aovs.channels + c];
  }
  return save_image(all, path);
}

}  // namespace dgtex::render
