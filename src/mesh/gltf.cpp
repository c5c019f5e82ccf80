#include <draco/compression/decode.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dgtex/io/atomic_file.hpp"
#include "dgtex/io/extension.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "loaded_mesh.hpp"

namespace dgtex {

namespace {

/// Whether `count` elements of `size` bytes, `stride` apart, starting at byte `start` lie within
/// a buffer of `length` bytes — without the arithmetic wrapping (offsets come from the file).
bool fits(std::size_t start, std::size_t stride, std::size_t count, std::size_t size,
          std::size_t length) {
  if (count == 0) return start <= length;
  if (start > length || size > length - start) return false;
  const std::size_t room = length - start - size;  // for the (count − 1) strides after the first
  return stride == 0 || count - 1 <= room / stride;
}

/// Whether accessor `a`'s elements (`size` bytes, `stride` apart) lie within buffer view `v`'s
/// buffer of `length` bytes; the two offsets' sum is checked too (both come from the file).
bool accessor_fits(const tinygltf::BufferView& v, const tinygltf::Accessor& a, std::size_t stride,
                   std::size_t size, std::size_t length) {
  return a.byteOffset <= std::size_t(-1) - v.byteOffset &&
         fits(v.byteOffset + a.byteOffset, stride, a.count, size, length);
}

/// The N-component FLOAT accessor `index` as rows; an error message on failure.
template <int N>
std::string read_floats(const tinygltf::Model& model, int index,
                        std::vector<Eigen::Matrix<double, 1, N>>& out) {
  if (index < 0 || index >= int(model.accessors.size())) return "accessor out of range";
  const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
  const int type = N == 2 ? TINYGLTF_TYPE_VEC2 : N == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.type != type)
    return "accessor " + std::to_string(index) + ": only FLOAT VEC" + std::to_string(N) +
           " is supported";
  if (a.bufferView < 0 || a.bufferView >= int(model.bufferViews.size()))
    return "accessor " + std::to_string(index) + ": no buffer view (sparse accessors unsupported)";
  const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
  if (v.buffer < 0 || v.buffer >= int(model.buffers.size()))
    return "accessor " + std::to_string(index) + ": buffer view names a missing buffer";
  const tinygltf::Buffer& b = model.buffers[std::size_t(v.buffer)];
  const std::size_t stride = v.byteStride ? v.byteStride : N * sizeof(float);
  if (!accessor_fits(v, a, stride, N * sizeof(float), b.data.size()))
    return "accessor " + std::to_string(index) + ": runs past the end of its buffer";
  const std::size_t start = v.byteOffset + a.byteOffset;
  out.resize(a.count);
  for (std::size_t k = 0; k < a.count; ++k) {
    float f[N];
    std::memcpy(f, b.data.data() + start + k * stride, sizeof f);
    for (int c = 0; c < N; ++c)
      out[k](c) = f[c];
  }
  return {};
}

std::string read_indices(const tinygltf::Model& model, int index, std::vector<int>& out) {
  if (index < 0 || index >= int(model.accessors.size())) return "index accessor out of range";
  const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
  if (a.bufferView < 0 || a.bufferView >= int(model.bufferViews.size()))
    return "index accessor without a buffer view";
  const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
  if (v.buffer < 0 || v.buffer >= int(model.buffers.size()))
    return "index buffer view names a missing buffer";
  const tinygltf::Buffer& b = model.buffers[std::size_t(v.buffer)];
  const int size = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                   : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                   : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                               : 0;
  if (size == 0 || a.type != TINYGLTF_TYPE_SCALAR) return "unsupported index type";
  const std::size_t stride = v.byteStride ? v.byteStride : std::size_t(size);
  if (!accessor_fits(v, a, stride, std::size_t(size), b.data.size()))
    return "indices run past the end of their buffer";
  const std::size_t start = v.byteOffset + a.byteOffset;
  out.resize(a.count);
  for (std::size_t k = 0; k < a.count; ++k) {
    std::uint32_t x = 0;
    std::memcpy(&x, b.data.data() + start + k * stride, std::size_t(size));
    out[k] = int(x);
  }
  return {};
}

/// One attribute of a Draco-decoded mesh, named by the extension's attribute map; absent from
/// the map: left empty.
template <int N>
std::string read_draco_attribute(const draco::Mesh& mesh, const tinygltf::Value& attributes,
                                 const char* name, std::vector<Eigen::Matrix<double, 1, N>>& out) {
  if (!attributes.Has(name)) return {};
  const tinygltf::Value& id = attributes.Get(name);
  const draco::PointAttribute* a =
      id.IsInt() ? mesh.GetAttributeByUniqueId(std::uint32_t(id.GetNumberAsInt())) : nullptr;
  if (!a || a->num_components() != N)
    return std::string("KHR_draco_mesh_compression: attribute ") + name +
           " is missing from the Draco stream or has the wrong size";
  out.resize(mesh.num_points());
  for (std::uint32_t p = 0; p < mesh.num_points(); ++p) {
    float f[N];
    if (!a->ConvertValue<float, N>(a->mapped_index(draco::PointIndex(p)), f))
      return std::string("KHR_draco_mesh_compression: attribute ") + name + " cannot be read";
    for (int c = 0; c < N; ++c)
      out[p](c) = f[c];
  }
  return {};
}

/// KHR_draco_mesh_compression: the primitive's attributes and triangles from its Draco buffer
/// view, decoded by Google's libdraco.
std::string read_draco(const tinygltf::Model& model, const tinygltf::Value& ext,
                       std::vector<Vec3<double>>& pos, std::vector<Vec3<double>>& nor,
                       std::vector<Vec2<double>>& tex, std::vector<Vec4<double>>& tan,
                       std::vector<int>& idx, const std::string& texcoord) {
  const tinygltf::Value& view = ext.Get("bufferView");
  const tinygltf::Value& attributes = ext.Get("attributes");
  if (!view.IsInt() || !attributes.IsObject())
    return "KHR_draco_mesh_compression: needs a bufferView and an attributes object";
  const int vi = view.GetNumberAsInt();
  if (vi < 0 || vi >= int(model.bufferViews.size()))
    return "KHR_draco_mesh_compression: buffer view " + std::to_string(vi) + " out of range";
  const tinygltf::BufferView& v = model.bufferViews[std::size_t(vi)];
  if (v.buffer < 0 || v.buffer >= int(model.buffers.size()))
    return "KHR_draco_mesh_compression: buffer view names a missing buffer";
  const tinygltf::Buffer& b = model.buffers[std::size_t(v.buffer)];
  if (!fits(v.byteOffset, 1, v.byteLength, 1, b.data.size()))
    return "KHR_draco_mesh_compression: buffer view runs past the end of its buffer";
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(b.data.data() + v.byteOffset), v.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return "KHR_draco_mesh_compression: " + decoded.status().error_msg_string();
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh) return "KHR_draco_mesh_compression: the stream holds no mesh";
  std::string e = read_draco_attribute<3>(*mesh, attributes, "POSITION", pos);
  if (e.empty()) e = read_draco_attribute<3>(*mesh, attributes, "NORMAL", nor);
  if (e.empty()) e = read_draco_attribute<2>(*mesh, attributes, texcoord.c_str(), tex);
  if (e.empty()) e = read_draco_attribute<4>(*mesh, attributes, "TANGENT", tan);
  if (!e.empty()) return e;
  if (pos.empty()) return "KHR_draco_mesh_compression: no POSITION";
  idx.resize(3 * std::size_t(mesh->num_faces()));
  for (std::uint32_t f = 0; f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k)
      idx[3 * f + std::size_t(k)] = int(face[k].value());
  }
  return {};
}

/// Extensions a file may require: Draco (decoded above) and those that only concern materials,
/// which this loader does not read.
bool supported_required_extension(const std::string& name) {
  return name == "KHR_draco_mesh_compression" || name.rfind("KHR_materials_", 0) == 0;
}

/// A glTF material as a Mesh material: its base-colour texture's file (resolved against the
/// file's directory; images embedded in a buffer or a data URI are not read) and its
/// KHR_texture_transform. The extension is defined on glTF's (s, t), t down:
/// (s′, t′) = offset + R·(scale ⊙ (s, t)), R·(x, y) = (x cos r + y sin r, −x sin r + y cos r)
/// (the specification's shader, `translation * rotation * scale`). With u = s, v = 1 − t on both
/// sides that is uv′ = uv·L + c, L = [[σx cos, σx sin], [−σy sin, σy cos]],
/// c = (o_x + σy sin, 1 − o_y − σy cos). (JSON holds no inf or NaN: prepare_gltf refuses 1e400.)
/// The texture coordinate set a material's base-colour texture reads: its `texCoord`, unless
/// its KHR_texture_transform names another (the extension's `texCoord` overrides); 0 without a
/// texture or a material.
int base_color_texcoord(const tinygltf::Model& model, int material) {
  if (material < 0 || std::size_t(material) >= model.materials.size()) return 0;
  const tinygltf::TextureInfo& info =
      model.materials[std::size_t(material)].pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0) return 0;
  int set = info.texCoord;
  const auto ext = info.extensions.find("KHR_texture_transform");
  if (ext != info.extensions.end() && ext->second.IsObject() && ext->second.Has("texCoord") &&
      ext->second.Get("texCoord").IsInt())
    set = ext->second.Get("texCoord").GetNumberAsInt();
  return set;
}

std::string read_material(const tinygltf::Model& model, int index, const std::string& dir,
                          Mesh::Material& out) {
  const tinygltf::Material& mat = model.materials[std::size_t(index)];
  out.name = mat.name.empty() ? "material " + std::to_string(index) : mat.name;
  const tinygltf::TextureInfo& info = mat.pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0 || std::size_t(info.index) >= model.textures.size()) return {};
  const int source = model.textures[std::size_t(info.index)].source;
  if (source >= 0 && std::size_t(source) < model.images.size()) {
    const std::string& uri = model.images[std::size_t(source)].uri;
    if (!uri.empty() && uri.rfind("data:", 0) != 0)
      out.diffuse_texture = (std::filesystem::path(dir) / uri).lexically_normal().string();
  }
  const auto ext = info.extensions.find("KHR_texture_transform");
  if (ext == info.extensions.end() || !ext->second.IsObject()) return {};
  const tinygltf::Value& t = ext->second;
  const auto pair = [&](const char* key, double fallback, double(&v)[2]) {
    v[0] = v[1] = fallback;
    if (!t.Has(key)) return true;
    const tinygltf::Value& a = t.Get(key);
    if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
      return false;
    v[0] = a.Get(0).GetNumberAsDouble(), v[1] = a.Get(1).GetNumberAsDouble();
    return true;
  };
  double offset[2], scale[2];
  double r = 0;
  if (t.Has("rotation")) {
    if (!t.Get("rotation").IsNumber()) return "KHR_texture_transform.rotation: not a number";
    r = t.Get("rotation").GetNumberAsDouble();
  }
  if (!pair("offset", 0, offset) || !pair("scale", 1, scale))
    return "KHR_texture_transform: offset and scale must be two numbers";
  const double c = std::cos(r), s = std::sin(r);
  out.uv_linear << scale[0] * c, scale[0] * s, -scale[1] * s, scale[1] * c;
  out.uv_offset = Vec2<double>(offset[0] + scale[1] * s, 1 - offset[1] - scale[1] * c);
  return {};
}

constexpr std::size_t kMaxGltfBytes = std::size_t(1) << 31;  // tinygltf takes 32-bit lengths
constexpr int kMaxJsonDepth = 128;

/// The file as tinygltf is to read it, after checks tinygltf does not make. The JSON (a .glb's
/// first chunk) is parsed once here — nlohmann's parser is iterative, tinygltf's is not — and a
/// file nested deeper than kMaxJsonDepth is refused (deeply nested `extras` overflow tinygltf's
/// stack). Draco primitives' `indices` are removed from the JSON, because tinygltf (built
/// without Draco) rejects an index accessor without a buffer view, which is what a Draco
/// primitive has; their triangles come from the Draco stream. An error, or empty.
std::string prepare_gltf(const std::string& path, bool binary, std::string& text,
                         std::vector<unsigned char>& bytes) {
  std::error_code ec;  // a directory or device: load_mesh() says so first, here file_size fails
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return "cannot open";
  if (size > kMaxGltfBytes) return "larger than 2 GiB";
  std::ifstream in(path, std::ios::binary);
  bytes.resize(std::size_t(size));
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    return "cannot read";
  std::size_t json_begin = 0, json_size = bytes.size();
  auto u32 = [&](std::size_t at) {
    std::uint32_t x;
    std::memcpy(&x, bytes.data() + at, 4);
    return x;
  };
  if (binary) {
    if (bytes.size() < 20 || std::memcmp(bytes.data(), "glTF", 4) != 0 || u32(4) != 2)
      return "not a glTF 2.0 binary (.glb) file";
    json_begin = 20, json_size = u32(12);
    if (u32(16) != 0x4E4F534Au || json_size > bytes.size() - 20)
      return "malformed .glb: the first chunk is not JSON or runs past the end of the file";
  }
  bool too_deep = false;
  nlohmann::json j = nlohmann::json::parse(
      bytes.begin() + std::ptrdiff_t(json_begin),
      bytes.begin() + std::ptrdiff_t(json_begin + json_size),
      [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        too_deep = too_deep || depth > kMaxJsonDepth;
        return !too_deep;
      },
      /*allow_exceptions=*/false);
  if (too_deep) return "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
  if (j.is_discarded()) return "malformed JSON";
  if (j.is_object() && j.contains("asset") && j["asset"].is_object() &&
      j["asset"].contains("version") && j["asset"]["version"].is_string()) {
    const std::string version = j["asset"]["version"];
    if (version.rfind("2.", 0) != 0) return "glTF " + version + " is not supported (glTF 2.0 only)";
  }
  bool changed = false;
  if (j.contains("meshes") && j["meshes"].is_array())
    for (nlohmann::json& mesh : j["meshes"])
      if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
        for (nlohmann::json& p : mesh["primitives"])
          if (p.is_object() && p.contains("extensions") && p["extensions"].is_object() &&
              p["extensions"].contains("KHR_draco_mesh_compression") && p.contains("indices")) {
            p.erase("indices");
            changed = true;
          }
  if (!binary) {
    text = changed ? j.dump() : std::string(bytes.begin(), bytes.end());
    bytes.clear();
    return {};
  }
  if (changed) {  // a new JSON chunk, padded with spaces to 4 bytes, before the rest
    std::string json = j.dump();
    json.resize((json.size() + 3) / 4 * 4, ' ');
    std::vector<unsigned char> out(20);
    std::memcpy(out.data(), bytes.data(), 20);
    const auto chunk = std::uint32_t(json.size());
    std::memcpy(out.data() + 12, &chunk, 4);
    out.insert(out.end(), json.begin(), json.end());
    out.insert(out.end(), bytes.begin() + std::ptrdiff_t(20 + json_size), bytes.end());
    const auto total = std::uint32_t(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    bytes = std::move(out);
  }
  return {};
}

}  // namespace

namespace {

/// The most vertices a glTF's instanced meshes may add up to (a small file can place one mesh
/// at many nodes): 2²⁶, about 6 GiB as a Mesh.
constexpr std::size_t kMaxInstancedVertices = std::size_t(1) << 26;

/// A mesh placed by a node: x_world = M·x (glTF's column vectors), M the product of the node's
/// and its ancestors' local matrices.
struct Instance {
  int mesh = 0;
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

/// A node's local matrix: `matrix` (column-major), or T·R·S from translation, rotation (a
/// quaternion x, y, z, w) and scale.
std::string local_matrix(const tinygltf::Node& n, Eigen::Matrix4d& m) {
  m.setIdentity();
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) return "a matrix of " + std::to_string(n.matrix.size()) + " numbers";
    for (int k = 0; k < 16; ++k)
      m(k % 4, k / 4) = n.matrix[std::size_t(k)];
  } else {
    if (!n.translation.empty() && n.translation.size() != 3) return "a translation not of 3";
    if (!n.rotation.empty() && n.rotation.size() != 4) return "a rotation not of 4";
    if (!n.scale.empty() && n.scale.size() != 3) return "a scale not of 3";
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    if (!n.rotation.empty()) {
      const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      if (!(q.norm() > 0) || !std::isfinite(q.norm())) return "a rotation that is not a quaternion";
      r = q.normalized().toRotationMatrix();
    }
    Eigen::Vector3d sc(1, 1, 1);
    if (!n.scale.empty()) sc = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    m.topLeftCorner<3, 3>() = r * sc.asDiagonal();
    if (!n.translation.empty())
      m.topRightCorner<3, 1>() =
          Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
  }
  if (!m.allFinite()) return "a transform that is not finite";
  return {};
}

/// The meshes the file's scene (its default scene, else its first) places, each with its
/// node's world matrix, in the order a depth-first walk of the scene's nodes meets them. A file
/// without scenes: every mesh once, where it stands. A node reached twice (glTF nodes have one
/// parent: a cycle, or a shared child) or out of range is an error naming it.
std::string scene_instances(const tinygltf::Model& model, std::vector<Instance>& out) {
  out.clear();
  if (model.scenes.empty()) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
      out.push_back({int(m), Eigen::Matrix4d::Identity()});
    return {};
  }
  const int scene = model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()
                        ? model.defaultScene
                        : 0;
  std::vector<char> seen(model.nodes.size(), 0);
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;  // explicit: no recursion on file depth
  const std::vector<int>& roots = model.scenes[std::size_t(scene)].nodes;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.emplace_back(*it, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    const auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || std::size_t(index) >= model.nodes.size())
      return "node " + std::to_string(index) + " does not exist";
    if (seen[std::size_t(index)]++)
      return "node " + std::to_string(index) + " is reached twice (a node has one parent)";
    const tinygltf::Node& node = model.nodes[std::size_t(index)];
    Eigen::Matrix4d local;
    if (const std::string e = local_matrix(node, local); !e.empty())
      return "node " + std::to_string(index) + ": " + e;
    const Eigen::Matrix4d world = parent * local;
    if (node.mesh >= 0) {
      if (std::size_t(node.mesh) >= model.meshes.size())
        return "node " + std::to_string(index) + ": mesh " + std::to_string(node.mesh) +
               " does not exist";
      out.push_back({node.mesh, world});
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
      stack.emplace_back(*it, world);
  }
  return {};
}

}  // namespace

static MeshLoad load_gltf_unchecked(const std::string& path) {
  MeshLoad out;
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = has_extension(path, ".glb");
  std::string text;
  std::vector<unsigned char> bytes;
  if (const std::string e = prepare_gltf(path, binary, text, bytes); !e.empty()) {
    out.error = path + ": " + e;
    return out;
  }
  std::error_code ec;
  const std::string file_dir =
      std::filesystem::absolute(std::filesystem::path(path).parent_path(), ec).string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                       unsigned(bytes.size()), file_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                                      unsigned(text.size()), file_dir);
  if (!ok) {
    out.error = path + ": " + (err.empty() ? "cannot read" : err);
    while (!out.error.empty() && out.error.back() == '\n')
      out.error.pop_back();
    return out;
  }
  for (const std::string& name : model.extensionsRequired)
    if (!supported_required_extension(name)) {
      out.error = path + ": requires the glTF extension " + name + ", which dgtex does not support";
      return out;
    }
  Mesh& m = out.mesh;
  bool normals = true, uvs = true, tangents = true;
  std::vector<int> material_of(model.materials.size(), -1);  // glTF material → m.materials
  std::vector<Instance> instances;
  if (const std::string e = scene_instances(model, instances); !e.empty()) {
    out.error = path + ": " + e;
    return out;
  }
  for (const Instance& instance : instances) {
    // Positions by the node's matrix, normals by its inverse transpose, tangents by its linear
    // part; a mirroring matrix (det < 0) turns the winding over (glTF 2.0 §3.7.4) and with it
    // the tangents' handedness.
    const Eigen::Matrix3d linear = instance.world.topLeftCorner<3, 3>();
    const Eigen::Vector3d offset = instance.world.topRightCorner<3, 1>();
    const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
    const bool mirrored = linear.determinant() < 0;
    if (!normal_matrix.allFinite()) {
      out.error = path + ": a node placing mesh " + std::to_string(instance.mesh) +
                  " has a singular transform";
      return out;
    }
    const std::size_t mi = std::size_t(instance.mesh);
    for (std::size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = model.meshes[mi].primitives[pi];
      const bool strip = p.mode == TINYGLTF_MODE_TRIANGLE_STRIP;
      const bool fan = p.mode == TINYGLTF_MODE_TRIANGLE_FAN;
      if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1 && !strip && !fan)
        continue;  // points and lines
      const std::string where =
          path + ": mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + ": ";
      auto attr = [&](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
      };
      std::vector<Vec3<double>> pos, nor;
      std::vector<Vec2<double>> tex;
      std::vector<Vec4<double>> tan;
      if (attr("POSITION") < 0) {
        out.error = where + "no POSITION";
        return out;
      }
      std::string e;
      std::vector<int> idx;
      // The mesh's (u, v) are the set its base-colour texture reads (TEXCOORD_0 unless the
      // material's texCoord says otherwise), which must then exist.
      const int set = base_color_texcoord(model, p.material);
      const std::string texcoord = "TEXCOORD_" + std::to_string(set);
      const auto draco = p.extensions.find("KHR_draco_mesh_compression");
      const bool compressed = draco != p.extensions.end();
      if (set < 0 || (set != 0 && !compressed && attr(texcoord.c_str()) < 0)) {
        out.error = where + "material " + std::to_string(p.material) +
                    "'s base-colour texture reads " + texcoord + ", which it does not have";
        return out;
      }
      if (compressed) {
        e = read_draco(model, draco->second, pos, nor, tex, tan, idx, texcoord);
      } else {
        e = read_floats<3>(model, attr("POSITION"), pos);
        if (e.empty() && attr("NORMAL") >= 0) e = read_floats<3>(model, attr("NORMAL"), nor);
        if (e.empty() && attr(texcoord.c_str()) >= 0)
          e = read_floats<2>(model, attr(texcoord.c_str()), tex);
        if (e.empty() && attr("TANGENT") >= 0) e = read_floats<4>(model, attr("TANGENT"), tan);
        if (e.empty() && p.indices >= 0) e = read_indices(model, p.indices, idx);
      }
      if (!e.empty()) {
        out.error = where + e;
        return out;
      }
      if (p.indices < 0 && !compressed)
        for (std::size_t k = 0; k < pos.size(); ++k)
          idx.push_back(int(k));
      normals = normals && nor.size() == pos.size();
      uvs = uvs && tex.size() == pos.size();
      tangents = tangents && tan.size() == pos.size();
      const int base = int(m.positions.size());
      const std::size_t first_triangle = m.triangles.size();
      if (m.positions.size() + pos.size() > kMaxInstancedVertices) {
        out.error = path + ": its meshes, as the scene's nodes place them, have more than " +
                    std::to_string(kMaxInstancedVertices) + " vertices";
        return out;
      }
      for (std::size_t k = 0; k < pos.size(); ++k) {
        m.positions.push_back((linear * pos[k].transpose() + offset).transpose());
        Vec3<double> n = Vec3<double>::Zero();
        if (k < nor.size()) {
          n = (normal_matrix * nor[k].transpose()).transpose();
          if (n.norm() > 0) n.normalize();
        }
        m.normals.push_back(n);
        m.uvs.push_back(k < tex.size() ? Vec2<double>(tex[k](0), 1 - tex[k](1))
                                       : Vec2<double>::Zero());
        Vec4<double> t = Vec4<double>::Zero();
        if (k < tan.size()) {
          Vec3<double> x = (linear * tan[k].head<3>().transpose()).transpose();
          if (x.norm() > 0) x.normalize();
          t << x, mirrored ? -tan[k](3) : tan[k](3);
        }
        m.file_tangents.push_back(t);
      }
      for (const int i : idx)
        if (i < 0 || i >= int(pos.size())) {
          out.error = where + "index " + std::to_string(i) + " out of range (" +
                      std::to_string(pos.size()) + " vertices)";
          return out;
        }
      // Triangle i of a strip or fan, as the glTF 2.0 specification orders its corners (a
      // strip alternates its winding so that every triangle faces the same way).
      if (strip) {
        for (std::size_t i = 0; i + 2 < idx.size(); ++i)
          m.triangles.push_back(
              {base + idx[i], base + idx[i + 1 + i % 2], base + idx[i + 2 - i % 2]});
      } else if (fan) {
        for (std::size_t i = 0; i + 2 < idx.size(); ++i)
          m.triangles.push_back({base + idx[i + 1], base + idx[i + 2], base + idx[0]});
      } else {
        for (std::size_t k = 0; k + 2 < idx.size(); k += 3)
          m.triangles.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
      }
      if (mirrored)
        for (std::size_t t = first_triangle; t < m.triangles.size(); ++t)
          std::swap(m.triangles[t][1], m.triangles[t][2]);
      // The primitive's material, for every triangle it added.
      int material = -1;
      if (p.material >= 0 && std::size_t(p.material) < model.materials.size()) {
        int& slot = material_of[std::size_t(p.material)];
        if (slot < 0) {
          Mesh::Material mm;
          if (const std::string me = read_material(model, p.material, file_dir, mm); !me.empty()) {
            out.error = path + ": material " + std::to_string(p.material) + ": " + me;
            return out;
          }
          m.materials.push_back(std::move(mm));
          slot = int(m.materials.size()) - 1;
        }
        material = slot;
      }
      m.face_materials.resize(m.triangles.size(), -1);
      std::fill(m.face_materials.begin() + std::ptrdiff_t(first_triangle), m.face_materials.end(),
                material);
    }
  }
  if (m.triangles.empty()) {
    out.error = path + ": no triangles (points and lines are not read)";
    return out;
  }
  if (!normals) m.normals.clear();
  if (!uvs) m.uvs.clear();
  if (!tangents) m.file_tangents.clear();
  if (m.materials.empty()) m.face_materials.clear();  // no materials named: both empty
  detail::finish_loaded_mesh(out, path);
  return out;
}

namespace {

/// Appends `values` (floats or uint32) to the buffer as a new view and accessor.
template <class T>
int add_accessor(tinygltf::Model& model, const std::vector<T>& values, int components, int type,
                 int component_type, int target) {
  tinygltf::Buffer& b = model.buffers[0];
  while (b.data.size() % 4)
    b.data.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.data.size();
  v.byteLength = values.size() * sizeof(T);
  v.target = target;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  b.data.insert(b.data.end(), bytes, bytes + v.byteLength);
  model.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = int(model.bufferViews.size()) - 1;
  a.componentType = component_type;
  a.type = type;
  a.count = values.size() / std::size_t(components);
  model.accessors.push_back(a);
  return int(model.accessors.size()) - 1;
}

}  // namespace

std::string save_gltf(const Mesh& m, const std::vector<Vec4<double>>& tangents,
                      const std::string& path) {
  if (const std::string e = validate_for_float(m); !e.empty()) return path + ": " + e;
  if (!tangents.empty() && tangents.size() != m.positions.size())
    return path + ": " + std::to_string(tangents.size()) + " tangents for " +
           std::to_string(m.positions.size()) + " vertices";
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "dgtex";
  model.buffers.emplace_back();
  std::vector<float> pos, nor, tex, tan;
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    for (int c = 0; c < 3; ++c) {
      pos.push_back(float(m.positions[v](c)));
      lo[c] = std::min(lo[c], double(pos.back())), hi[c] = std::max(hi[c], double(pos.back()));
    }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  const int array = TINYGLTF_TARGET_ARRAY_BUFFER;
  prim.attributes["POSITION"] =
      add_accessor(model, pos, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, array);
  model.accessors.back().minValues = lo;
  model.accessors.back().maxValues = hi;
  if (m.normals.size() == m.positions.size()) {
    for (const auto& n : m.normals)
      for (int c = 0; c < 3; ++c)
        nor.push_back(float(n(c)));
    prim.attributes["NORMAL"] =
        add_accessor(model, nor, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, array);
  }
  if (m.uvs.size() == m.positions.size()) {
    for (const auto& uv : m.uvs)
      tex.push_back(float(uv(0))), tex.push_back(float(1 - uv(1)));
    prim.attributes["TEXCOORD_0"] =
        add_accessor(model, tex, 2, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT, array);
  }
  if (!tangents.empty()) {
    for (const auto& t : tangents)
      for (int c = 0; c < 4; ++c)
        tan.push_back(float(t(c)));
    prim.attributes["TANGENT"] =
        add_accessor(model, tan, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT, array);
  }
  std::vector<std::uint32_t> idx;
  for (const auto& t : m.triangles)
    for (int c = 0; c < 3; ++c)
      idx.push_back(std::uint32_t(t[c]));
  prim.indices =
      add_accessor(model, idx, 1, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  const bool binary = has_extension(path, ".glb");
  tinygltf::TinyGLTF writer;
  const std::string tmp = temporary_sibling(path);  // atomically: then a rename
  if (!writer.WriteGltfSceneToFile(&model, tmp, true, true, true, binary)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return path + ": cannot write";
  }
  return commit_file(tmp, path);
}

MeshLoad load_gltf(const std::string& path) {
  // A malformed file must give an error, whatever throws underneath (found by the fuzzer).
  try {
    return load_gltf_unchecked(path);
  } catch (const std::exception& e) {
    MeshLoad out;
    out.error = path + ": malformed glTF (" + e.what() + ")";
    return out;
  }
}

MeshLoad load_mesh(const std::string& path) {
  MeshLoad out;
  // A directory or a device under a mesh's name is said to be one before any reader sees it
  // (their messages would be "no faces", a stream exception, or an endless read).
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    out.error = path + ": not a regular file";
    return out;
  }
  if (has_extension(path, ".gltf") || has_extension(path, ".glb")) return load_gltf(path);
  if (has_extension(path, ".obj")) return load_obj(path);
  if (has_extension(path, ".ply")) return load_ply(path);
  out.error = path + ": unsupported mesh format (OBJ, glTF, PLY)";
  return out;
}

}  // namespace dgtex
