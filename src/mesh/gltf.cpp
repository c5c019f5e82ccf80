#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "dgtex/io/atomic_file.hpp"
#include "dgtex/io/extension.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "loaded_mesh.hpp"

namespace dgtex {

namespace {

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
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && start + stride * (a.count - 1) + N * sizeof(float) > b.data.size())
    return "accessor " + std::to_string(index) + ": runs past the end of its buffer";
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
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && start + stride * (a.count - 1) + size > b.data.size())
    return "indices run past the end of their buffer";
  out.resize(a.count);
  for (std::size_t k = 0; k < a.count; ++k) {
    std::uint32_t x = 0;
    std::memcpy(&x, b.data.data() + start + k * stride, std::size_t(size));
    out[k] = int(x);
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
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    out.error = path + ": " + (err.empty() ? "cannot read" : err);
    while (!out.error.empty() && out.error.back() == '\n')
      out.error.pop_back();
    return out;
  }
  Mesh& m = out.mesh;
  bool normals = true, uvs = true, tangents = true;
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& p = model.meshes[mi].primitives[pi];
      if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) continue;  // points, lines, strips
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
      std::string e = read_floats<3>(model, attr("POSITION"), pos);
      if (e.empty() && attr("NORMAL") >= 0) e = read_floats<3>(model, attr("NORMAL"), nor);
      if (e.empty() && attr("TEXCOORD_0") >= 0) e = read_floats<2>(model, attr("TEXCOORD_0"), tex);
      if (e.empty() && attr("TANGENT") >= 0) e = read_floats<4>(model, attr("TANGENT"), tan);
      std::vector<int> idx;
      if (e.empty() && p.indices >= 0) e = read_indices(model, p.indices, idx);
      if (!e.empty()) {
        out.error = where + e;
        return out;
      }
      if (p.indices < 0)
        for (std::size_t k = 0; k < pos.size(); ++k)
          idx.push_back(int(k));
      normals = normals && nor.size() == pos.size();
      uvs = uvs && tex.size() == pos.size();
      tangents = tangents && tan.size() == pos.size();
      const int base = int(m.positions.size());
      for (std::size_t k = 0; k < pos.size(); ++k) {
        m.positions.push_back(pos[k]);
        m.normals.push_back(k < nor.size() ? nor[k] : Vec3<double>::Zero());
        m.uvs.push_back(k < tex.size() ? Vec2<double>(tex[k](0), 1 - tex[k](1))
                                       : Vec2<double>::Zero());
        m.file_tangents.push_back(k < tan.size() ? tan[k] : Vec4<double>::Zero());
      }
      for (std::size_t k = 0; k + 2 < idx.size(); k += 3) {
        for (int c = 0; c < 3; ++c)
          if (idx[k + c] < 0 || idx[k + c] >= int(pos.size())) {
            out.error = where + "index " + std::to_string(idx[k + c]) + " out of range (" +
                        std::to_string(pos.size()) + " vertices)";
            return out;
          }
        m.triangles.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
      }
    }
  if (m.triangles.empty()) {
    out.error = path + ": no triangles";
    return out;
  }
  if (!normals) m.normals.clear();
  if (!uvs) m.uvs.clear();
  if (!tangents) m.file_tangents.clear();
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
  if (const std::string e = validate(m); !e.empty()) return path + ": " + e;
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
