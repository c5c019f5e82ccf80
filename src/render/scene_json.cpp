#include "dgtex/render/scene_json.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include "json_positions.hpp"

namespace dgtex::render {

namespace {

using nlohmann::json;

/// Every number in a scene is bounded in magnitude (documented in docs/scene-format.md): so that
/// no product of scene values (an intensity over a squared distance, a scale cubed) overflows
/// into ∞ or ∞·0 = NaN.
constexpr double max_magnitude = 1e9;

struct SceneError {
  std::string path;  ///< where in the document
  std::string what;
};

/// A name table for a choice: a braced list here, or the library's own (kFilterNames, …).
template <class E>
using Names = std::initializer_list<NamedValue<E>>;

std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index(const std::string& path, std::size_t k) {
  return path + "[" + std::to_string(k) + "]";
}

/// Typed access to one JSON object, which at the end checks that every key was read.
class Fields {
 public:
  Fields(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j.is_object()) throw SceneError{path_, "expected an object, got " + describe(j)};
  }
  const std::string& path() const { return path_; }
  bool has(std::string_view key) const { return j_.contains(key); }

  const json* get(std::string_view key) {
    used_.emplace_back(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& require(std::string_view key) {
    const json* v = get(key);
    if (!v) throw SceneError{path_, "missing required key \"" + std::string(key) + "\""};
    return *v;
  }

  double number(std::string_view key, double fallback, double lo = -max_magnitude,
                double hi = max_magnitude, bool open_lo = false) {
    const json* v = get(key);
    if (!v) return fallback;
    return number_of(*v, join(path_, key), lo, hi, open_lo);
  }
  int integer(std::string_view key, int fallback, int lo, int hi) {
    const json* v = get(key);
    if (!v) return fallback;
    if (!v->is_number_integer() || v->get<long long>() < lo || v->get<long long>() > hi)
      throw SceneError{join(path_, key), "expected an integer in [" + std::to_string(lo) + ", " +
                                             std::to_string(hi) + "], got " + describe(*v)};
    return v->get<int>();
  }
  bool boolean(std::string_view key, bool fallback) {
    const json* v = get(key);
    if (!v) return fallback;
    if (!v->is_boolean())
      throw SceneError{join(path_, key), "expected true or false, got " + describe(*v)};
    return v->get<bool>();
  }
  std::string string(std::string_view key, const std::string& fallback) {
    const json* v = get(key);
    if (!v) return fallback;
    if (!v->is_string())
      throw SceneError{join(path_, key), "expected a string, got " + describe(*v)};
    return v->get<std::string>();
  }
  template <int N>
  Eigen::Matrix<double, 1, N> vector(std::string_view key,
                                     const Eigen::Matrix<double, 1, N>& fallback) {
    const json* v = get(key);
    if (!v) return fallback;
    return vector_of<N>(*v, join(path_, key));
  }
  template <class E, class Table>
  E choice(std::string_view key, E fallback, const Table& names) {
    const json* v = get(key);
    if (!v) return fallback;
    return choice_of(*v, join(path_, key), names);
  }

  /// Every key of the object must have been read: unknown keys are errors.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool known = false;
      for (const std::string& k : used_)
        known = known || k == it.key();
      if (!known) {
        std::string list;
        for (const std::string& k : used_)
          list += (list.empty() ? "" : ", ") + k;
        throw SceneError{join(path_, it.key()),
                         "unknown key \"" + it.key() + "\" (expected one of: " + list + ")"};
      }
    }
  }

  static double number_of(const json& v, const std::string& path, double lo, double hi,
                          bool open_lo = false) {
    if (!v.is_number()) throw SceneError{path, "expected a number, got " + describe(v)};
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (open_lo && x == lo)) {
      std::ostringstream range;
      range << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
      throw SceneError{path, "expected a number in " + range.str() + ", got " + describe(v)};
    }
    return x;
  }
  template <int N>
  static Eigen::Matrix<double, 1, N> vector_of(const json& v, const std::string& path) {
    if (!v.is_array() || v.size() != N)
      throw SceneError{
          path, "expected an array of " + std::to_string(N) + " numbers, got " + describe(v)};
    Eigen::Matrix<double, 1, N> out;
    for (int k = 0; k < N; ++k)
      out(k) =
          number_of(v[std::size_t(k)], index(path, std::size_t(k)), -max_magnitude, max_magnitude);
    return out;
  }
  template <class Table>
  static auto choice_of(const json& v, const std::string& path, const Table& names) {
    std::string list;
    for (const auto& [n, e] : names) {
      if (v.is_string() && v.get<std::string>() == n) return e;
      list += (list.empty() ? "" : ", ") + std::string(n);
    }
    throw SceneError{path, "expected one of " + list + "; got " + describe(v)};
  }

 private:
  const json& j_;
  std::string path_;
  std::vector<std::string> used_;
};

double number_in(Fields& f, std::string_view key, double fallback, KnobRange r) {
  return f.number(key, fallback, r.lo, r.hi, r.open_below);
}

/// The filter keys shared by "render" and a material's "filter" object.
void read_filter(Fields& f, FilterOptions& o) {
  o.filter = f.choice("filter", o.filter, kFilterNames);
  o.norm = f.choice("norm", o.norm, kNormNames);
  o.max_anisotropy = float(number_in(f, "max_aniso", o.max_anisotropy, kMaxAnisotropyRange));
  o.lod_bias = float(number_in(f, "lod_bias", o.lod_bias, kLodBiasRange));
  o.ewa_sigma = float(number_in(f, "ewa_sigma", o.ewa_sigma, kEwaSigmaRange));
  o.ewa_cutoff = float(number_in(f, "ewa_cutoff", o.ewa_cutoff, kEwaCutoffRange));
  o.ewa_minor_texels =
      float(number_in(f, "ewa_minor_texels", o.ewa_minor_texels, kEwaMinorTexelsRange));
}

Color color(Fields& f, std::string_view key, const Color& fallback) {
  const Color c = f.vector<3>(key, fallback);
  if ((c.array() < 0).any())
    throw SceneError{join(f.path(), key), "expected a colour with components ≥ 0"};
  return c;
}

Vec3<double> direction(Fields& f, std::string_view key, const Vec3<double>& fallback) {
  const Vec3<double> d = f.vector<3>(key, fallback);
  if (!(d.norm() > 0)) throw SceneError{join(f.path(), key), "expected a non-zero vector"};
  return d;
}

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

class SceneReader {
 public:
  SceneReader(std::string base_dir) : base_dir_(std::move(base_dir)) {}

  void read(const json& root, Scene& scene) {
    Fields f(root, "");
    if (const json* c = f.get("camera")) read_camera(*c, scene.camera);
    if (const json* r = f.get("render")) read_render(*r, scene.render);
    if (const json* t = f.get("textures")) {
      if (!t->is_object()) throw SceneError{"textures", "expected an object of named textures"};
      for (auto it = t->begin(); it != t->end(); ++it)
        read_texture(it.key(), it.value(), scene);
    }
    if (const json* m = f.get("materials")) {
      if (!m->is_object()) throw SceneError{"materials", "expected an object of named materials"};
      for (auto it = m->begin(); it != m->end(); ++it)
        read_material(it.key(), it.value(), scene);
    }
    const json& objects = f.require("objects");
    if (!objects.is_array()) throw SceneError{"objects", "expected an array of objects"};
    for (std::size_t k = 0; k < objects.size(); ++k)
      scene.objects.push_back(read_object(objects[k], index("objects", k), scene));
    if (const json* e = f.get("environment")) scene.environment = read_environment(*e);
    if (scene.environment && scene.environment->samples > 0 && !ambient_given_)
      scene.render.ambient = Color::Zero();  // the environment is the scene's sky light
    if (const json* l = f.get("lights")) {
      if (!l->is_array()) throw SceneError{"lights", "expected an array of lights"};
      for (std::size_t k = 0; k < l->size(); ++k)
        scene.lights.push_back(read_light((*l)[k], index("lights", k)));
    }
    f.finish();
  }

 private:
  std::string base_dir_;
  bool ambient_given_ = false;

  EnvironmentDesc read_environment(const json& j) {
    Fields f(j, "environment");
    EnvironmentDesc e;
    e.path = resolve(base_dir_, f.string("path", ""));
    if (e.path.empty()) throw SceneError{"environment", "an environment needs a \"path\""};
    e.rotation = f.number("rotation", e.rotation, -360, 360);
    e.intensity = f.number("intensity", e.intensity, 0, max_magnitude);
    e.samples = f.integer("samples", e.samples, 0, 1024);
    e.fallback_sky = f.boolean("fallback_sky", e.fallback_sky);
    f.finish();
    return e;
  }

  void read_camera(const json& j, CameraDesc& c) {
    Fields f(j, "camera");
    c.projection = f.choice(
        "projection", c.projection,
        Names<CameraDesc::Projection>{{"perspective", CameraDesc::Projection::perspective},
                                      {"orthographic", CameraDesc::Projection::orthographic}});
    c.eye = f.vector<3>("eye", c.eye);
    c.target = f.vector<3>("target", c.target);
    c.up = direction(f, "up", c.up);
    c.fov_y_degrees = f.number("fov_y", c.fov_y_degrees, 0, 179, true);
    c.ortho_height = f.number("ortho_height", c.ortho_height, 0, max_magnitude, true);
    c.width = f.integer("width", c.width, 1, kMaxImageSide);
    c.height = f.integer("height", c.height, 1, kMaxImageSide);
    f.finish();
    if (!((c.target - c.eye).norm() > 0)) throw SceneError{"camera.target", "equals the eye"};
    if (!((c.target - c.eye).normalized().cross(c.up.normalized()).norm() > 1e-9))
      throw SceneError{"camera.up", "is parallel to the view direction"};
  }

  void read_render(const json& j, RenderDesc& r) {
    Fields f(j, "render");
    r.spp = f.integer("spp", r.spp, 1, kMaxSpp);
    read_filter(f, r.filter);
    r.footprint = f.choice("footprint", r.footprint, kFootprintModelNames);
    r.max_depth = f.integer("max_depth", r.max_depth, 0, 64);
    r.background = color(f, "background", r.background);
    ambient_given_ = f.has("ambient");
    r.ambient = color(f, "ambient", r.ambient);
    r.specular_aa = f.boolean("specular_aa", r.specular_aa);
    r.texture_cache_mb = f.integer("texture_cache_mb", r.texture_cache_mb, 1, kMaxTextureCacheMb);
    r.max_texture_texels =
        f.integer("max_texture_texels", int(r.max_texture_texels), 1, int(kMaxTextureTexelsLimit));
    f.finish();
  }

  void read_texture(const std::string& name, const json& j, Scene& scene) {
    const std::string path = "textures." + name;
    Fields f(j, path);
    TextureDesc t;
    t.name = name;
    t.kind = f.choice("type", TextureDesc::Kind::checker,
                      Names<TextureDesc::Kind>{{"image", TextureDesc::Kind::image},
                                               {"checker", TextureDesc::Kind::checker},
                                               {"grid", TextureDesc::Kind::grid}});
    if (t.kind == TextureDesc::Kind::image) {
      t.path = resolve(base_dir_, f.string("path", ""));
      if (t.path.empty()) throw SceneError{path, "an image texture needs a \"path\""};
    }
    t.transfer = f.choice("transfer", t.transfer, kTransferNames);
    t.wrap = f.choice("wrap", t.wrap, kWrapNames);
    t.squares = f.integer("squares", t.squares, 1, 4096);
    t.line_width = f.number("line_width", t.line_width, 0, 1, true);
    if (const json* c = f.get("colors")) {
      if (!c->is_array() || c->size() != 2)
        throw SceneError{join(path, "colors"), "expected two colours [[r,g,b], [r,g,b]]"};
      t.color_a = Fields::vector_of<3>((*c)[0], index(join(path, "colors"), 0));
      t.color_b = Fields::vector_of<3>((*c)[1], index(join(path, "colors"), 1));
    }
    t.resolution = f.integer("resolution", t.resolution, 1, kMaxImageSide);
    t.missing_color = color(f, "missing_color", t.missing_color);
    if (const json* fb = f.get("fallback"))
      t.fallback =
          Fields::choice_of(*fb, join(path, "fallback"),
                            Names<TextureDesc::Kind>{{"checker", TextureDesc::Kind::checker},
                                                     {"grid", TextureDesc::Kind::grid}});
    f.finish();
    scene.textures.push_back(t);
  }

  int texture_ref(Fields& f, std::string_view key, const Scene& scene) {
    const json* v = f.get(key);
    if (!v) return -1;
    if (!v->is_string()) throw SceneError{join(f.path(), key), "expected a texture name"};
    for (std::size_t k = 0; k < scene.textures.size(); ++k)
      if (scene.textures[k].name == v->get<std::string>()) return int(k);
    throw SceneError{join(f.path(), key), "no texture named " + describe(*v)};
  }

  void read_material(const std::string& name, const json& j, Scene& scene) {
    const std::string path = "materials." + name;
    Fields f(j, path);
    MaterialDesc m;
    m.name = name;
    m.kind = f.choice("type", m.kind,
                      Names<MaterialDesc::Kind>{{"diffuse", MaterialDesc::Kind::diffuse},
                                                {"mirror", MaterialDesc::Kind::mirror},
                                                {"glass", MaterialDesc::Kind::glass},
                                                {"glossy", MaterialDesc::Kind::glossy}});
    const bool surface =
        m.kind == MaterialDesc::Kind::diffuse || m.kind == MaterialDesc::Kind::glossy;
    m.color = color(f, "color", surface ? m.color : Color(1, 1, 1));
    m.texture = texture_ref(f, "texture", scene);
    m.mapping = f.choice("mapping", m.mapping,
                         Names<Mapping>{{"uv", Mapping::uv},
                                        {"planar", Mapping::planar},
                                        {"cylindrical", Mapping::cylindrical},
                                        {"spherical", Mapping::spherical},
                                        {"cube", Mapping::cube},
                                        {"solid", Mapping::solid}});
    m.uv_scale = f.vector<2>("uv_scale", m.uv_scale);
    m.uv_offset = f.vector<2>("uv_offset", m.uv_offset);
    m.solid_scale = f.number("solid_scale", m.solid_scale, 0, max_magnitude, true);
    m.ior = f.number("ior", m.ior, 0, 10, true);
    m.bump = texture_ref(f, "bump", scene);
    m.bump_scale = f.number("bump_scale", m.bump_scale);
    m.normal_map = texture_ref(f, "normal_map", scene);
    if (m.kind == MaterialDesc::Kind::glossy) {
      if (const json* r = f.get("roughness")) {
        const std::string rp = join(path, "roughness");
        m.roughness = r->is_number() ? Vec2<double>::Constant(Fields::number_of(*r, rp, 0, 1))
                                     : Fields::vector_of<2>(*r, rp);
        if (!((m.roughness.array() >= 0).all() && (m.roughness.array() <= 1).all()))
          throw SceneError{rp, "expected roughness in [0, 1] (one value, or [along u, along v])"};
      }
      m.metallic = f.number("metallic", m.metallic, 0, 1);
      m.roughness_texture = texture_ref(f, "roughness_texture", scene);
      m.metallic_texture = texture_ref(f, "metallic_texture", scene);
    }
    if (const json* fo = f.get("filter")) {
      Fields ff(*fo, join(path, "filter"));
      FilterOptions o = scene.render.filter;
      read_filter(ff, o);
      ff.finish();
      m.filter = o;
    }
    f.finish();
    if (m.mapping == Mapping::solid && m.texture >= 0)
      throw SceneError{join(path, "texture"),
                       "the solid mapping uses the built-in solid checker; remove \"texture\""};
    scene.materials.push_back(m);
  }

  void read_transform(const json& j, const std::string& path, ObjectDesc& o) {
    Fields f(j, path);
    Mat3<double> scale = Mat3<double>::Identity();
    if (const json* s = f.get("scale")) {
      if (s->is_number()) {
        scale *= Fields::number_of(*s, join(path, "scale"), 0, max_magnitude, true);
      } else {
        const Vec3<double> v = Fields::vector_of<3>(*s, join(path, "scale"));
        if (!(v.array().abs() > 0).all())
          throw SceneError{join(path, "scale"), "scale factors must be non-zero"};
        scale = v.asDiagonal();
      }
    }
    Mat3<double> rotation = Mat3<double>::Identity();
    if (const json* r = f.get("rotate")) {
      // One [x, y, z, degrees] or a list of them, applied in order.
      const bool single = r->is_array() && !r->empty() && (*r)[0].is_number();
      const json list = single ? json::array({*r}) : *r;
      if (!list.is_array() || list.empty())
        throw SceneError{join(path, "rotate"), "expected [x, y, z, degrees] or a list of them"};
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string p = single ? join(path, "rotate") : index(join(path, "rotate"), k);
        const Vec4<double> a = Fields::vector_of<4>(list[k], p);
        const Vec3<double> axis = a.head<3>();
        if (!(axis.norm() > 0)) throw SceneError{p, "the rotation axis is zero"};
        // Row vectors: x·R with R the transpose of the column-vector rotation matrix.
        const Mat3<double> r_col =
            Eigen::AngleAxisd(a(3) * std::numbers::pi / 180, axis.normalized().transpose())
                .toRotationMatrix();
        rotation = rotation * r_col.transpose();
      }
    }
    o.translation = f.vector<3>("translate", o.translation);
    f.finish();
    o.linear = scale * rotation;
  }

  ObjectDesc read_object(const json& j, const std::string& path, const Scene& scene) {
    Fields f(j, path);
    ObjectDesc o;
    o.kind = f.choice("type", o.kind,
                      Names<ObjectDesc::Kind>{{"plane", ObjectDesc::Kind::plane},
                                              {"sphere", ObjectDesc::Kind::sphere},
                                              {"cylinder", ObjectDesc::Kind::cylinder},
                                              {"cone", ObjectDesc::Kind::cone},
                                              {"torus", ObjectDesc::Kind::torus},
                                              {"bilinear", ObjectDesc::Kind::bilinear_patch},
                                              {"bezier", ObjectDesc::Kind::bezier_patch},
                                              {"mesh", ObjectDesc::Kind::mesh}});
    o.name = f.string("name", "");
    const json& mat = f.require("material");
    if (!mat.is_string()) throw SceneError{join(path, "material"), "expected a material name"};
    for (std::size_t k = 0; k < scene.materials.size(); ++k)
      if (scene.materials[k].name == mat.get<std::string>()) o.material = int(k);
    if (o.material < 0)
      throw SceneError{join(path, "material"), "no material named " + describe(mat)};
    using K = ObjectDesc::Kind;
    if (o.kind == K::sphere || o.kind == K::cylinder || o.kind == K::cone || o.kind == K::torus)
      o.radius = f.number("radius", o.radius, 0, max_magnitude, true);
    if (o.kind == K::torus) {
      o.minor_radius = f.number("minor_radius", o.minor_radius, 0, max_magnitude, true);
      if (!(o.minor_radius < o.radius))
        throw SceneError{join(path, "minor_radius"),
                         "must be smaller than \"radius\" (a ring torus)"};
    }
    if (o.kind == K::cylinder || o.kind == K::cone)
      o.height = f.number("height", o.height, 0, max_magnitude, true);
    if (o.kind == K::bilinear_patch || o.kind == K::bezier_patch) {
      const std::size_t n = o.kind == K::bilinear_patch ? 4 : 16;
      if (const json* c = f.get("control")) {
        const std::string cp = join(path, "control");
        if (!c->is_array() || c->size() != n)
          throw SceneError{cp, "expected an array of " + std::to_string(n) +
                                   " points [x, y, z], got " + describe(*c)};
        for (std::size_t k = 0; k < n; ++k)
          o.control.push_back(Fields::vector_of<3>((*c)[k], index(cp, k)));
      }
    }
    if (o.kind == K::plane) {
      o.size = f.vector<2>("size", o.size);
      if ((o.size.array() < 0).any()) throw SceneError{join(path, "size"), "expected sizes ≥ 0"};
    }
    if (o.kind == K::mesh) {
      o.path = resolve(base_dir_, f.string("path", ""));
      if (o.path.empty()) throw SceneError{path, "a mesh needs a \"path\""};
      o.file_materials = f.boolean("file_materials", o.file_materials);
      o.optional = f.boolean("optional", o.optional);
    }
    if (const json* t = f.get("transform")) read_transform(*t, join(path, "transform"), o);
    f.finish();
    if (std::abs(o.linear.determinant()) < 1e-300)
      throw SceneError{join(path, "transform"), "the transform is singular"};
    return o;
  }

  LightDesc read_light(const json& j, const std::string& path) {
    Fields f(j, path);
    LightDesc l;
    l.kind = f.choice("type", l.kind,
                      Names<LightDesc::Kind>{{"directional", LightDesc::Kind::directional},
                                             {"point", LightDesc::Kind::point}});
    if (l.kind == LightDesc::Kind::directional)
      l.direction = direction(f, "direction", l.direction);
    if (l.kind == LightDesc::Kind::point) l.position = f.vector<3>("position", l.position);
    l.color = color(f, "color", l.color);
    l.intensity = f.number("intensity", l.intensity, 0, max_magnitude);
    f.finish();
    return l;
  }
};

std::string position_prefix(const std::string& source, detail::TextPosition p) {
  return source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": ";
}

}  // namespace

SceneParse parse_scene(std::string_view text, const std::string& source,
                       const std::string& base_dir) {
  SceneParse out;
  out.scene.source = source;
  detail::JsonPositions positions;
  json root;
  try {
    root = detail::parse_with_positions(text, positions);
  } catch (const json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L,
    // column C: what"; keep "what" and put the position in front, compiler style.
    const std::string what = e.what();
    const std::size_t colon = what.find(": ", what.find("parse error"));
    out.error =
        position_prefix(source, detail::JsonPositions::at(text, e.byte > 0 ? e.byte - 1 : 0)) +
        (colon == std::string::npos ? what : what.substr(colon + 2));
    return out;
  } catch (const detail::DuplicateKey& d) {
    const detail::TextPosition first = detail::JsonPositions::at(text, d.first);
    out.error = position_prefix(source, detail::JsonPositions::at(text, d.offset)) + d.path +
                ": duplicate key (first at line " + std::to_string(first.line) + ", column " +
                std::to_string(first.column) + ")";
    return out;
  } catch (const detail::ParseFailure& f) {
    out.error = position_prefix(source, detail::JsonPositions::at(text, f.offset)) + f.what;
    return out;
  } catch (const std::exception& e) {  // e.g. invalid UTF-8 reported by the DOM builder
    out.error = source + ": " + e.what();
    return out;
  }
  try {
    SceneReader(base_dir).read(root, out.scene);
  } catch (const SceneError& e) {
    out.error = position_prefix(source, positions.find(e.path, text)) +
                (e.path.empty() ? "" : e.path + ": ") + e.what;
    out.scene = Scene{};
  } catch (const json::exception& e) {  // a type mismatch not caught above: still no crash
    out.error = source + ": " + e.what();
    out.scene = Scene{};
  }
  return out;
}

SceneParse load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    SceneParse out;
    out.error = path + ": is a directory, not a scene file";
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SceneParse out;
    out.error = path + ": cannot open";
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace dgtex::render
