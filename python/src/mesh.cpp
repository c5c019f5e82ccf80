// mesh/: OBJ, glTF and PLY meshes, §2 tangents and §3 vertex curvature.
#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "dgtex/mesh/curvature.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/mesh/mikktspace.hpp"
#include "dgtex/mesh/tangents.hpp"

namespace dgtex::python {

namespace {

using MeshPtr = std::shared_ptr<Mesh>;

/// A read-only (V, k) view of a vector of fixed-size rows, kept alive by the mesh.
template <class Row>
py::array rows_of(const MeshPtr& mesh, const std::vector<Row>& v) {
  using Scalar = std::remove_cvref_t<decltype(v[0][0])>;
  constexpr py::ssize_t k = sizeof(Row) / sizeof(Scalar);
  if (v.empty()) return py::array_t<Scalar>(std::vector<py::ssize_t>{0, k});
  py::array a(py::dtype::of<Scalar>(), std::vector<py::ssize_t>{py::ssize_t(v.size()), k},
              std::vector<py::ssize_t>{py::ssize_t(sizeof(Row)), py::ssize_t(sizeof(Scalar))},
              &v[0][0], detail::keep_alive(mesh));
  detail::make_read_only(a);
  return a;
}

template <class Row, int K>
std::vector<Row> rows_from(py::handle obj, const char* name, py::ssize_t n) {
  const Array<double> a = input<double>(obj, name, {K}, n);
  std::vector<Row> out(std::size_t(a.shape(0)));
  for (py::ssize_t r = 0; r < a.shape(0); ++r)
    for (int c = 0; c < K; ++c)
      out[std::size_t(r)](c) = a.at(r, c);
  return out;
}

MeshPtr make_mesh(py::handle positions, py::handle triangles, py::handle normals, py::handle uvs) {
  auto m = std::make_shared<Mesh>();
  m->positions = rows_from<Vec3<double>, 3>(positions, "positions", -1);
  const auto n = py::ssize_t(m->positions.size());
  if (!normals.is_none()) m->normals = rows_from<Vec3<double>, 3>(normals, "normals", n);
  if (!uvs.is_none()) m->uvs = rows_from<Vec2<double>, 2>(uvs, "uvs", n);
  const py::array t = checked(triangles, "triangles", {3});
  const char kind = t.dtype().kind();
  if (kind != 'i' && kind != 'u') throw py::value_error("triangles: expected integer indices");
  const Array<long long> idx = input<long long>(triangles, "triangles", {3});
  m->triangles.resize(std::size_t(idx.shape(0)));
  for (py::ssize_t f = 0; f < idx.shape(0); ++f)
    for (int k = 0; k < 3; ++k) {
      const long long v = idx.at(f, k);
      if (v < 0 || v >= n)
        throw py::value_error("triangles: face " + std::to_string(f) + " has vertex index " +
                              std::to_string(v) + " (" + std::to_string(n) + " vertices)");
      m->triangles[std::size_t(f)][std::size_t(k)] = int(v);
    }
  if (const std::string e = validate(*m); !e.empty()) throw py::value_error(e);
  return m;
}

py::dict curvature_arrays(const std::vector<VertexCurvature>& c) {
  const auto n = py::ssize_t(c.size());
  py::array_t<double> k1(n), k2(n), mean(n), gauss(n), d1({n, py::ssize_t(3)}),
      d2({n, py::ssize_t(3)});
  py::array_t<bool> valid(n);
  for (py::ssize_t v = 0; v < n; ++v) {
    const VertexCurvature& x = c[std::size_t(v)];
    k1.mutable_at(v) = x.kappa1, k2.mutable_at(v) = x.kappa2;
    mean.mutable_at(v) = x.mean, gauss.mutable_at(v) = x.gaussian;
    valid.mutable_at(v) = x.valid;
    for (int k = 0; k < 3; ++k)
      d1.mutable_at(v, k) = x.direction1(k), d2.mutable_at(v, k) = x.direction2(k);
  }
  py::dict d;
  d["kappa1"] = k1, d["kappa2"] = k2, d["mean_curvature"] = mean, d["gaussian_curvature"] = gauss;
  d["direction1"] = d1, d["direction2"] = d2, d["valid"] = valid;
  return d;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh, MeshPtr>(m, "Mesh",
                            "A triangle mesh: positions (V, 3), per-vertex normals (V, 3) and uvs "
                            "(V, 2) (empty when the source had none), triangles (F, 3) int32. "
                            "Arrays are read-only views.")
      .def(py::init(&make_mesh), py::arg("positions"), py::arg("triangles"),
           py::arg("normals") = py::none(), py::arg("uvs") = py::none())
      .def_property_readonly("positions",
                             [](const MeshPtr& me) { return rows_of(me, me->positions); })
      .def_property_readonly("normals", [](const MeshPtr& me) { return rows_of(me, me->normals); })
      .def_property_readonly("uvs", [](const MeshPtr& me) { return rows_of(me, me->uvs); })
      .def_property_readonly("triangles",
                             [](const MeshPtr& me) { return rows_of(me, me->triangles); })
      .def_property_readonly("face_materials",
                             [](const MeshPtr& me) {
                               return py::array_t<int>(py::ssize_t(me->face_materials.size()),
                                                       me->face_materials.data());
                             })
      .def("__repr__", [](const MeshPtr& me) {
        return "<dgtex.Mesh " + std::to_string(me->positions.size()) + " vertices, " +
               std::to_string(me->triangles.size()) + " triangles>";
      });

  m.def(
      "load_mesh",
      [](py::object path) {
        const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
        MeshLoad l;
        {
          py::gil_scoped_release unlocked;
          l = load_mesh(p);
        }
        if (!l.ok()) throw py::value_error(l.error);
        return std::make_shared<Mesh>(std::move(l.mesh));
      },
      py::arg("path"),
      "An OBJ, glTF (.gltf/.glb) or PLY mesh; ValueError with file:line for bad files");
  m.def(
      "tangents",
      [](const MeshPtr& mesh, const std::string& mode) {
        if (mode != "mikktspace")
          throw py::value_error(
              "mode: expected 'mikktspace', got '" + mode +
              "' (a glTF TANGENT's w is the same v-up sign: glTF normal maps have +Y up)");
        std::vector<VertexTangent> t;
        {
          py::gil_scoped_release unlocked;
          t = vertex_tangents(*mesh);
        }
        py::array_t<double> out({py::ssize_t(t.size()), py::ssize_t(4)});
        for (std::size_t v = 0; v < t.size(); ++v) {
          const Vec4<double> x = mikktspace_layout(t[v]);
          for (int k = 0; k < 4; ++k)
            out.mutable_at(py::ssize_t(v), k) = x(k);
        }
        return out;
      },
      py::arg("mesh"), py::arg("mode") = "mikktspace",
      "The seed's §2 per-vertex tangents as (V, 4): unit tangent xyz and the bitangent sign w "
      "(bitangent = w · n × t, along +v), in MikkTSpace's layout (also a glTF TANGENT's).");
  m.def(
      "mikktspace_tangents",
      [](const MeshPtr& mesh) {
        MikkTSpaceResult r;
        {
          py::gil_scoped_release unlocked;
          r = mikktspace_tangents(*mesh);
        }
        if (!r.ok()) throw py::value_error(r.error);
        const auto n = py::ssize_t(mesh->triangles.size());
        py::array_t<float> t({n, py::ssize_t(3), py::ssize_t(4)});
        py::array_t<bool> derived({n, py::ssize_t(3)});
        auto tv = t.mutable_unchecked<3>();
        auto dv = derived.mutable_unchecked<2>();
        for (py::ssize_t f = 0; f < n; ++f)
          for (py::ssize_t k = 0; k < 3; ++k) {
            const CornerTangent& c = r.corners[std::size_t(3 * f + k)];
            for (py::ssize_t i = 0; i < 3; ++i)
              tv(f, k, i) = c.tangent(i);
            tv(f, k, 3) = c.sign;
            dv(f, k) = c.derived;
          }
        return py::make_tuple(t, derived);
      },
      py::arg("mesh"),
      "MikkTSpace's tangents (genTangSpaceDefault), per triangle corner: a (T, 3, 4) float32 "
      "array (unit tangent xyz, sign w; bitangent = w · n × t along +v) and a (T, 3) bool "
      "array, False where no usable face reached the corner (MikkTSpace's default (1,0,0), -1).");
  m.def(
      "curvature",
      [](const MeshPtr& mesh) {
        std::vector<VertexCurvature> c;
        {
          py::gil_scoped_release unlocked;
          c = vertex_curvatures(*mesh);
        }
        return curvature_arrays(c);
      },
      py::arg("mesh"),
      "Per-vertex curvature (§3, Rusinkiewicz): dict of kappa1 ≥ kappa2, mean_curvature, "
      "gaussian_curvature (V,), direction1, direction2 (V, 3), valid (V,) bool");
}

}  // namespace dgtex::python
