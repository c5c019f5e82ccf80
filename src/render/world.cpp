#include "dgtex/render/world.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <Eigen/SVD>

#include <cmath>
#include <filesystem>
#include <limits>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/shading/specular_aa.hpp"
#include "dgtex/texture/procedural.hpp"
#include "dgtex/texture/texture_file.hpp"
#include "exact_shapes.hpp"
#include "mesh_scene.hpp"
#include "patches.hpp"

namespace dgtex::render {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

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

/// Whether the file's TANGENT can frame normal maps: one per vertex, finite, a direction and a
/// sign (glTF: w = ±1).
bool usable_file_tangents(const Mesh& m) {
  if (m.file_tangents.size() != m.vertex_count()) return false;
  for (const Vec4<double>& t : m.file_tangents)
    if (!t.allFinite() || !(t.head<3>().norm() > 0) || std::abs(std::abs(t(3)) - 1) > 1e-3)
      return false;
  return true;
}

std::string where(const Scene& s, std::size_t object) {
  const ObjectDesc& o = s.objects[object];
  return s.source + ": objects[" + std::to_string(object) + "]" +
         (o.name.empty() ? "" : " (" + o.name + ")") + ": ";
}

}  // namespace

struct World::Impl {
  Scene scene;
  std::vector<MaterialDesc> materials;
  std::vector<Texture> textures;
  std::shared_ptr<TileCache> tile_cache;  ///< tiled files' tiles, under the scene's budget
  std::vector<std::optional<Texture>> normal_moments;  ///< by texture index
  std::optional<Environment> environment;
  std::vector<std::string> warnings;
  std::vector<Mat3<double>> inverse_linear;  ///< per object: L⁻¹
  /// The objects intersected in closed form, each with a world-space ball holding it.
  struct Analytic {
    int id = 0;
    Vec3<double> centre = Vec3<double>::Zero();
    double radius2 = inf;  ///< squared; inf: unbounded
  };
  std::vector<Analytic> analytic;
  std::vector<detail::MeshData> meshes;  ///< by Embree geometry id
  bool has_patches = false;              ///< shadow rays then take the exact path
  detail::EmbreeScene bvh;

  /// The closest analytic hit in (t_min, t_max): its t and object, or t = inf.
  double intersect_analytic(const Vec3<double>& o, const Vec3<double>& d, double t_min,
                            double t_max, int& object) const {
    double best = inf;
    const double dd = d.squaredNorm();
    for (const Analytic& a : analytic) {
      const double t_hi = std::min(t_max, best);
      if (a.radius2 < inf) {
        // The ray's interval inside the ball must meet (t_min, t_hi), else no hit is possible.
        const Vec3<double> oc = o - a.centre;
        const double b = oc.dot(d), disc = b * b - dd * (oc.squaredNorm() - a.radius2);
        if (!(disc >= 0)) continue;
        const double s = std::sqrt(disc);
        if ((-b + s) / dd <= t_min || (-b - s) / dd >= t_hi) continue;
      }
      const ObjectDesc& obj = scene.objects[std::size_t(a.id)];
      const Mat3<double>& linv = inverse_linear[std::size_t(a.id)];
      const double t = detail::intersect_exact(obj, (o - obj.translation) * linv, d * linv, t_min,
                                               t_hi);  // object space, same t
      if (t < best) best = t, object = a.id;
    }
    return best;
  }

  /// Fills `hit` on an exact object at world point x (patches: at the refined `uv`).
  void fill_exact(int id, const Vec3<double>& x, const Vec2<double>& uv, SurfaceHit& hit) const {
    const ObjectDesc& obj = scene.objects[std::size_t(id)];
    const Mat3<double>& linv = inverse_linear[std::size_t(id)];
    hit.object = id;
    hit.material = obj.material;
    hit.object_position = (x - obj.translation) * linv;
    hit.surface_uv = true;
    hit.shading_tangents.setZero();
    hit.tangent_sign = 0;
    detail::ExactPoint p;
    if (obj.kind == ObjectDesc::Kind::bilinear_patch ||
        obj.kind == ObjectDesc::Kind::bezier_patch) {
      p.uv = uv;  // the refined hit's, no inversion
      p.derivatives = detail::patch_derivatives(obj, uv(0), uv(1));
      const Vec3<double> c = p.derivatives.dpdu.cross(p.derivatives.dpdv);
      if (c.norm() > 0) p.normal = c.normalized();
    } else {
      p = detail::exact_point(obj, hit.object_position);
    }
    hit.uv = p.uv;
    hit.surface =
        neighborhood_from_derivatives(to_world(p.derivatives, obj.linear, obj.translation), p.uv);
    if (hit.surface.valid()) {
      hit.geometric_normal = hit.shading_normal = hit.surface.normal;
      hit.shading_tangents = hit.surface.tangents;
      return;
    }
    // A pole or an apex: (u,v) has no derivatives there (the texture lookup's Status says so),
    // but the closed-form normal still shades and reflects.
    hit.surface.position = x;
    hit.geometric_normal = hit.shading_normal = (p.normal * linv.transpose()).normalized();
  }

  void fill_mesh(const detail::MeshData& m, int face, double b1, double b2, SurfaceHit& hit) const {
    const TriangleHit th = m.hit(face, b1, b2, hit.shading_tangents, hit.tangent_sign);
    const ObjectDesc& obj = scene.objects[std::size_t(m.object)];
    hit.object = m.object;
    hit.material = m.face_material[std::size_t(face)];
    hit.surface = th.surface;
    hit.uv = th.uv;
    hit.surface_uv = m.frames[std::size_t(face)].uv_parameters;
    hit.geometric_normal = m.frames[std::size_t(face)].normal;
    hit.shading_normal = th.shading_normal;
    hit.object_position =
        (th.surface.position - obj.translation) * inverse_linear[std::size_t(m.object)];
  }
};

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
std::vector<std::string> World::texture_errors() const {
  std::vector<std::string> out;
  for (const Texture& t : impl_->textures)
    for (std::string& e : dgtex::texture_errors(t))
      out.push_back(std::move(e));
  return out;
}

std::vector<std::string> World::texture_warnings() const {
  std::vector<std::string> out;
  for (const Texture& t : impl_->textures)
    for (std::string& w : dgtex::texture_warnings(t))
      out.push_back(std::move(w));
  return out;
}

TileCacheStats World::tile_cache_stats() const {
  return impl_->tile_cache->stats();
}

const Texture* World::normal_moments(int index) const {
  const auto& m = impl_->normal_moments;
  return index >= 0 && std::size_t(index) < m.size() && m[std::size_t(index)]
             ? &*m[std::size_t(index)]
             : nullptr;
}
const Environment* World::environment() const {
  return impl_->environment ? &*impl_->environment : nullptr;
}
const Mat3<double>& World::object_from_world(int index) const {
  return impl_->inverse_linear[std::size_t(index)];
}
const std::vector<std::string>& World::warnings() const {
  return impl_->warnings;
}

bool World::intersect(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                      double t_max, SurfaceHit& hit) const {
  if (!origin.allFinite() || !direction.allFinite() || !(direction.squaredNorm() > 0)) return false;
  int object = -1;
  const double analytic_t = impl_->intersect_analytic(origin, direction, t_min, t_max, object);
  detail::MeshRayHit mh;
  const bool on_mesh =
      impl_->bvh.intersect(origin, direction, t_min, std::min(t_max, analytic_t), mh);
  const auto exact = [&](int id, double t, const Vec2<double>& uv) {
    hit.t = t;
    impl_->fill_exact(id, origin + t * direction, uv, hit);
    return true;
  };
  if (!on_mesh) return analytic_t < inf && exact(object, analytic_t, Vec2<double>::Zero());
  const detail::MeshData& m = impl_->meshes[std::size_t(mh.mesh)];
  if (m.patch) {
    // The tessellation's hit is the initial guess; Newton finds the patch's own intersection.
    const auto& tri = m.tri[std::size_t(mh.face)];
    Vec2<double> uv =
        (1 - mh.b1 - mh.b2) * m.uv[tri[0]] + mh.b1 * m.uv[tri[1]] + mh.b2 * m.uv[tri[2]];
    const ObjectDesc& obj = impl_->scene.objects[std::size_t(m.object)];
    const Mat3<double>& linv = impl_->inverse_linear[std::size_t(m.object)];
    double t = mh.t;
    if (detail::refine_patch_hit(obj, (origin - obj.translation) * linv, direction * linv, uv, t) &&
        !(t > t_min && t < std::min(t_max, analytic_t))) {
      // The patch's exact hit lies outside the interval (its tessellation did not): no hit on
      // it here; the closer analytic object, if any, stands.
      return analytic_t < inf && exact(object, analytic_t, Vec2<double>::Zero());
    }
    // (No convergence — a grazing ray — leaves the tessellated hit and its uv.)
    return exact(m.object, t, uv);
  }
  impl_->fill_mesh(m, mh.face, mh.b1, mh.b2, hit);
  hit.t = (hit.surface.position - origin).dot(direction);  // from the double-precision point
  return true;
}

bool World::occluded(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                     double t_max) const {
  int object = -1;
  if (impl_->intersect_analytic(origin, direction, t_min, t_max, object) < inf) return true;
  if (impl_->bvh.empty()) return false;
  if (impl_->has_patches) {
    SurfaceHit scratch;
    return intersect(origin, direction, t_min, t_max, scratch);  // exact
  }
  return impl_->bvh.occluded(origin, direction, t_min, t_max);
}

Image rasterize(const TextureDesc& t) {
  return t.kind == TextureDesc::Kind::checker
             ? rasterize_checker(t.resolution, t.squares, t.color_a, t.color_b)
             : rasterize_grid(t.resolution, t.squares, t.line_width, t.color_a, t.color_b);
}

WorldLoad World::load(const Scene& scene) {
  WorldLoad out;
  auto impl = std::make_unique<Impl>();
  impl->scene = scene;
  impl->materials = scene.materials;
  impl->tile_cache = std::make_shared<TileCache>(std::size_t(scene.render.texture_cache_mb) << 20);
  // The files are independent — textures (decoded, their pyramids built), the environment and
  // the meshes with their materials' textures — so they load at once, in parallel, and are then
  // taken in the scene's order (errors and warnings come out as from a sequential load).
  struct Loaded {
    Texture texture;
    std::string error, warning;
  };
  std::vector<Loaded> loaded(scene.textures.size());
  std::optional<EnvironmentLoad> environment;
  struct MeshFile {
    std::optional<MeshLoad> mesh;     ///< loaded, if the object is a mesh whose file exists
    std::vector<TextureLoad> images;  ///< its file materials' textures, by material
  };
  std::vector<MeshFile> mesh_files(scene.objects.size());
  tbb::task_group files;
  const auto max_texels = std::size_t(scene.render.max_texture_texels);
  if (const std::optional<EnvironmentDesc>& e = scene.environment)
    files.run(
        [&] { environment = load_environment(e->path, e->rotation, e->intensity, max_texels); });
  files.run([&] {
    tbb::parallel_for(std::size_t(0), scene.objects.size(), [&](std::size_t k) {
      const ObjectDesc& obj = scene.objects[k];
      if (obj.kind != ObjectDesc::Kind::mesh ||
          (obj.optional && !std::filesystem::exists(obj.path)))
        return;
      MeshFile& f = mesh_files[k];
      f.mesh = load_mesh(obj.path);
      if (!f.mesh->ok() || !obj.file_materials) return;
      const Mesh& mesh = f.mesh->mesh;
      f.images.resize(mesh.materials.size());
      TextureFileOptions options;
      options.cache = impl->tile_cache;
      options.max_texels = max_texels;
      tbb::parallel_for(std::size_t(0), mesh.materials.size(), [&](std::size_t m) {
        if (!mesh.materials[m].diffuse_texture.empty())
          f.images[m] = load_texture(mesh.materials[m].diffuse_texture, options);
      });
    });
  });
  // (The group is waited for before any exception leaves: a task_group destroyed unwaited
  // throws, and during unwinding that would terminate.)
  const auto load_textures = [&] {
    tbb::parallel_for(std::size_t(0), scene.textures.size(), [&](std::size_t k) {
      const TextureDesc& t = scene.textures[k];
      Loaded& l = loaded[k];
      if (t.kind != TextureDesc::Kind::image) {
        l.texture = Texture(rasterize(t), t.wrap);
        return;
      }
      TextureFileOptions options;
      options.transfer = t.transfer;
      options.wrap_u = options.wrap_v = t.wrap;
      options.cache = impl->tile_cache;
      options.missing_color.head<3>() = t.missing_color.cast<float>();
      options.max_texels = max_texels;
      TextureLoad img = load_texture(t.path, options);
      if (img.ok()) {
        l.texture = std::move(img.texture);
        return;
      }
      if (!t.fallback) {
        l.error = scene.source + ": textures." + t.name + ": " + img.error;
        return;
      }
      TextureDesc stand_in = t;
      stand_in.kind = *t.fallback;
      l.warning =
          "texture " + t.name + ": " + img.error +
          (std::filesystem::exists(t.path) ? std::string()
                                           : std::string(" (is assimp-testmodels installed?)")) +
          "; using a procedural " +
          (stand_in.kind == TextureDesc::Kind::checker ? "checker" : "grid");
      l.texture = Texture(rasterize(stand_in), t.wrap);
    });
  };
  try {
    load_textures();
  } catch (...) {
    files.wait();
    throw;
  }
  files.wait();
  for (Loaded& l : loaded) {
    if (!l.error.empty()) {
      out.error = l.error;
      return out;
    }
    if (!l.warning.empty()) impl->warnings.push_back(l.warning);
    impl->textures.push_back(std::move(l.texture));
  }

  // Normal maps' second moments (one pyramid the size of the map's), for specular AA.
  impl->normal_moments.resize(impl->textures.size());
  for (const MaterialDesc& m : impl->materials)
    if (m.normal_map >= 0 && !impl->normal_moments[std::size_t(m.normal_map)]) {
      const Texture& t = impl->textures[std::size_t(m.normal_map)];
      if (t.storage() != Texture::Storage::resident) {
        impl->warnings.push_back("material " + m.name +
                                 ": a tiled or UDIM normal map has no second-moment texture; "
                                 "its specular anti-aliasing uses the footprint's curvature "
                                 "only");
        continue;
      }
      impl->normal_moments[std::size_t(m.normal_map)].emplace(normal_map_moments(t.level(0)),
                                                              t.wrap_u(), t.wrap_v());
    }

  if (const std::optional<EnvironmentDesc>& e = scene.environment) {
    EnvironmentLoad env = std::move(*environment);
    if (!env.ok() && e->fallback_sky) {
      impl->warnings.push_back("environment: " + env.error +
                               " (is blender-data installed?); using a procedural sky");
      env.environment.emplace(
          gradient_sky(128, Vec3<double>(0.25, 0.45, 0.9), Vec3<double>(0.8, 0.85, 0.9),
                       Vec3<double>(0.3, 0.28, 0.25)),
          e->rotation, e->intensity);
      env.error.clear();
    }
    if (!env.ok()) {
      out.error = scene.source + ": environment: " + env.error;
      return out;
    }
    // (Slightly negative texels, a lossy codec's ringing, read as 0: documented, not warned
    // about — every Blender HDRI has some; Environment::clamped_texels() counts them.)
    impl->environment = std::move(env.environment);
  }

  std::vector<detail::MeshData> meshes;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const ObjectDesc& obj = scene.objects[k];
    impl->inverse_linear.push_back(obj.linear.inverse());
    if (obj.kind == ObjectDesc::Kind::bilinear_patch ||
        obj.kind == ObjectDesc::Kind::bezier_patch) {
      // A fine tessellation for Embree: its hits start the exact Newton refinement.
      const Mesh grid = detail::patch_tessellation(obj);
      detail::MeshData m;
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
      // The object-space ball in world space: centre mapped, radius times L's largest
      // stretch, padded so that rounding never culls a true hit.
      const detail::BoundingBall ball = detail::object_bound(obj);
      Impl::Analytic a;
      a.id = int(k);
      if (ball.radius < inf) {
        const double stretch = Eigen::JacobiSVD<Mat3<double>>(obj.linear).singularValues()(0);
        const double r = ball.radius * stretch * (1 + 1e-9);
        a.centre = ball.centre * obj.linear + obj.translation;
        a.radius2 = r * r;
      }
      impl->analytic.push_back(a);
      continue;
    }
    if (!mesh_files[k].mesh) {  // optional, and not found
      impl->warnings.push_back("object " + (obj.name.empty() ? std::to_string(k) : obj.name) +
                               ": " + obj.path +
                               " not found (is assimp-testmodels installed?); left out");
      continue;
    }
    const MeshLoad& ml = *mesh_files[k].mesh;
    if (!ml.ok()) {
      out.error = where(scene, k) + ml.error;
      return out;
    }
    const Mesh& mesh = ml.mesh;
    detail::MeshData m;
    m.object = int(k);
    const Mat3<double> normal_map = impl->inverse_linear.back().transpose();
    for (const auto& p : mesh.positions)
      m.p.push_back(p * obj.linear + obj.translation);
    for (const auto& n : mesh.normals)
      m.n.push_back((n * normal_map).normalized());
    m.uv = mesh.uvs;
    m.tri = mesh.triangles;
    if (!mesh.uvs.empty()) {
      // Normal maps are baked against MikkTSpace in object space (or the file's own TANGENT):
      // computed there and carried to world space by the object's linear map, the sign
      // flipping with a mirroring one (n × t turns over with the normal).
      const double flip = obj.linear.determinant() < 0 ? -1 : 1;
      auto tangent_to_world = [&](const Vec3<double>& t, double w) {
        const Vec3<double> x = t * obj.linear;
        return x.norm() > 0 ? Vec4<double>(x(0) / x.norm(), x(1) / x.norm(), x(2) / x.norm(),
                                           w < 0 ? -flip : flip)
                            : Vec4<double>(0, 0, 0, 0);
      };
      m.corner_tangents.resize(3 * mesh.triangles.size());
      if (usable_file_tangents(mesh)) {
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
          for (std::size_t c = 0; c < 3; ++c) {
            const Vec4<double>& x = mesh.file_tangents[std::size_t(mesh.triangles[t][c])];
            m.corner_tangents[3 * t + c] = tangent_to_world(x.head<3>(), x(3));
          }
      } else {
        const MikkTSpaceResult mt = mikktspace_tangents(mesh);
        if (!mt.ok()) {
          out.error = where(scene, k) + mt.error;
          return out;
        }
        for (std::size_t c = 0; c < mt.corners.size(); ++c)
          m.corner_tangents[c] =
              tangent_to_world(mt.corners[c].tangent.cast<double>(), mt.corners[c].sign);
      }
    }
    // File materials: one renderer material per textured MTL material.
    std::vector<int> file_material(mesh.materials.size(), obj.material);
    if (obj.file_materials) {
      std::vector<TextureLoad>& images = mesh_files[k].images;  // loaded with the mesh
      for (std::size_t f = 0; f < mesh.materials.size(); ++f) {
        const auto& mm = mesh.materials[f];
        if (mm.diffuse_texture.empty()) continue;
        if (!images[f].ok()) {
          out.error = where(scene, k) + "material " + mm.name + ": " + images[f].error;
          return out;
        }
        impl->textures.push_back(std::move(images[f].texture));
        MaterialDesc md = scene.materials[std::size_t(obj.material)];
        md.name = (obj.name.empty() ? "mesh" : obj.name) + "/" + mm.name;
        md.texture = int(impl->textures.size()) - 1;
        md.mapping = Mapping::uv;
        md.uv_scale = Vec2<double>(1, 1);
        md.uv_offset = mm.uv_offset;  // the file's texture transform (identity for OBJ)
        md.uv_linear = mm.uv_linear;
        file_material[f] = int(impl->materials.size());
        impl->materials.push_back(md);
      }
    }
    for (std::size_t f = 0; f < m.tri.size(); ++f) {
      const int fm = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
      m.face_material.push_back(fm >= 0 ? file_material[std::size_t(fm)] : obj.material);
    }
    m.prepare();
    meshes.push_back(std::move(m));
  }

  if (!meshes.empty()) {
    if (std::string e = impl->bvh.build(meshes); !e.empty()) {
      out.error = std::move(e);
      return out;
    }
    impl->meshes = std::move(meshes);
  }
  out.world.reset(new World(std::move(impl)));
  return out;
}

}  // namespace dgtex::render
