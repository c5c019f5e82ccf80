// geometry/: neighbourhoods (§1) from numpy derivatives and of the built-in surfaces.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "surfaces.hpp"

namespace dgtex::python {

Vec3<double> vec3(py::handle obj, const char* name) {
  const Array<double> a = input<double>(obj, name, {}, 3);
  const Vec3<double> v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite()) throw py::value_error(std::string(name) + ": not finite");
  return v;
}

namespace {

template <class S>
Neighborhoods from_derivatives(const std::array<py::handle, 6>& d, py::handle uv_obj) {
  static constexpr const char* names[6] = {"P", "Pu", "Pv", "Puu", "Puv", "Pvv"};
  const py::ssize_t n = checked(d[0], "P", {3}).shape(0);
  std::array<Array<S>, 6> arrays;
  std::array<std::vector<Vec3<S>>, 6> storage;
  std::array<std::span<const Vec3<S>>, 6> spans;
  for (int k = 0; k < 6; ++k) {
    arrays[k] = input<S>(d[k], names[k], {3}, n);
    spans[k] = rows<Vec3<S>>(arrays[k], storage[k]);
  }
  Array<S> uv;
  std::vector<Vec2<S>> uv_storage;
  std::span<const Vec2<S>> uv_span;
  if (!uv_obj.is_none()) {
    uv = input<S>(uv_obj, "uv", {2}, n);
    uv_span = rows<Vec2<S>>(uv, uv_storage);
  }
  Neighborhoods out = Neighborhoods::make<S>(std::size_t(n));
  {
    py::gil_scoped_release unlocked;
    neighborhoods_from_derivatives(
        DerivativeArrays<S>{spans[0], spans[1], spans[2], spans[3], spans[4], spans[5]}, uv_span,
        std::span(out.get<S>()));
  }
  return out;
}

template <class S, class Surface>
Neighborhoods surface_neighborhoods(const Surface& surface, py::handle uv_obj) {
  Array<S> uv = input<S>(uv_obj, "uv", {2});
  std::vector<Vec2<S>> storage;
  const std::span<const Vec2<S>> span = rows<Vec2<S>>(uv, storage);
  Neighborhoods out = Neighborhoods::make<S>(span.size());
  {
    py::gil_scoped_release unlocked;
    neighborhoods(surface, span, std::span(out.get<S>()));
  }
  return out;
}

template <class S, class Surface>
py::array positions(const Surface& surface, py::handle uv) {
  return map_rows_to_array<S, Vec2<S>, Vec3<S>>(
      uv, "uv", [&](const Vec2<S>& p) { return surface.position(p(0), p(1)); });
}

template <class S, class Surface>
py::array uv_of(const Surface& surface, py::handle x) {
  return map_rows_to_array<S, Vec3<S>, Vec2<S>>(x, "points",
                                                [&](const Vec3<S>& p) { return surface.uv_of(p); });
}

/// The methods every surface class has.
template <class Surface64>
void surface_methods(py::class_<Surface64>& c) {
  c.def(
      "positions",
      [](const Surface64& s, py::handle uv) {
        return is_float32(uv) ? positions<float>(in_precision<float>(s), uv)
                              : positions<double>(s, uv);
      },
      py::arg("uv"), "p(u, v) of every row of uv (N, 2) → (N, 3)");
  if constexpr (requires(const Surface64& s) { s.uv_of(Vec3<double>()); })
    c.def(
        "uv_of",
        [](const Surface64& s, py::handle x) {
          return is_float32(x) ? uv_of<float>(in_precision<float>(s), x) : uv_of<double>(s, x);
        },
        py::arg("points"),
        "(u, v) of points on the surface (N, 3) → (N, 2): positions()'s inverse");
}

}  // namespace

void bind_geometry(py::module_& m) {
  BatchClass<Neighborhood>(m, "Neighborhoods",
                           "Neighbourhoods of N surface points (§1): read-only arrays that view "
                           "the library's records; invalid elements have every field but "
                           "position and uv zero.")
      .field(
          "position", [](const auto& r) -> const auto& { return r.position; }, "(N, 3) x")
      .field(
          "normal", [](const auto& r) -> const auto& { return r.normal; },
          "(N, 3) unit normal n = x_u × x_v / |x_u × x_v|")
      .field(
          "uv", [](const auto& r) -> const auto& { return r.uv; }, "(N, 2) (u, v)")
      .field(
          "tangents", [](const auto& r) -> const auto& { return r.tangents; },
          "(N, 2, 3) T: rows x_u, x_v")
      .rows(
          "hessian", [](const auto& r) -> const auto& { return r.hessian; },
          "(N, 3, 3) rows x_uu, x_uv, x_vv")
      .field(
          "metric", [](const auto& r) -> const auto& { return r.metric; },
          "(N, 2, 2) first fundamental form G = T Tᵀ")
      .field(
          "curvature", [](const auto& r) -> const auto& { return r.curvature; },
          "(N, 2, 2) second fundamental form D = n·H")
      .field(
          "gaussian_curvature", [](const auto& r) -> const auto& { return r.gaussian_curvature; },
          "(N,) K")
      .field(
          "mean_curvature", [](const auto& r) -> const auto& { return r.mean_curvature; },
          "(N,) H = (κ1 + κ2)/2 (κ > 0 bends towards n)")
      .field(
          "kappa1", [](const auto& r) -> const auto& { return r.kappa1; }, "(N,) κ1 ≥ κ2")
      .field(
          "kappa2", [](const auto& r) -> const auto& { return r.kappa2; }, "(N,) κ2")
      .field(
          "direction1", [](const auto& r) -> const auto& { return r.direction1; },
          "(N, 3) unit principal direction of κ1")
      .field(
          "direction2", [](const auto& r) -> const auto& { return r.direction2; },
          "(N, 3) unit principal direction of κ2 = n × direction1")
      .field(
          "flipped", [](const auto& r) -> const auto& { return r.flipped; },
          "(N,) bool: the normal was reversed from its source's rule")
      .status([](const auto& r) { return r.status; })
      .done();

  m.def(
      "neighborhoods_from_derivatives",
      [](py::handle P, py::handle Pu, py::handle Pv, py::handle Puu, py::handle Puv, py::handle Pvv,
         py::handle uv) {
        const std::array<py::handle, 6> d{P, Pu, Pv, Puu, Puv, Pvv};
        return is_float32(P) ? from_derivatives<float>(d, uv) : from_derivatives<double>(d, uv);
      },
      py::arg("P"), py::arg("Pu"), py::arg("Pv"), py::arg("Puu"), py::arg("Puv"), py::arg("Pvv"),
      py::arg("uv") = py::none(),
      "Neighbourhoods (§1.2–1.9) from a surface's position and derivatives at N points, each "
      "(N, 3); uv (N, 2) is carried along (zeros when omitted). float32 P runs in float32, "
      "anything else in float64.");

  m.def(
      "neighborhoods",
      [](py::handle surface, py::handle uv) {
        return is_float32(uv) ? with_surface<float>(surface,
                                                    [&](const auto& s) {
                                                      return surface_neighborhoods<float>(s, uv);
                                                    })
                              : with_surface<double>(surface, [&](const auto& s) {
                                  return surface_neighborhoods<double>(s, uv);
                                });
      },
      py::arg("surface"), py::arg("uv"),
      "The neighbourhood (§1) of a built-in surface at every row of uv (N, 2), batched, in the "
      "precision of uv (float32, else float64).");

  py::class_<Plane<double>> plane(m, "Plane", "p = origin + u·edge_u + v·edge_v");
  plane
      .def(py::init([](py::handle o, py::handle eu, py::handle ev) {
             return Plane<double>{vec3(o, "origin"), vec3(eu, "edge_u"), vec3(ev, "edge_v")};
           }),
           py::arg("origin") = std::array<double, 3>{0, 0, 0},
           py::arg("edge_u") = std::array<double, 3>{1, 0, 0},
           py::arg("edge_v") = std::array<double, 3>{0, 1, 0})
      .def("__repr__", [](const Plane<double>&) { return "dgtex.Plane(...)"; });
  surface_methods(plane);

  py::class_<Sphere<double>> sphere(m, "Sphere",
                                    "Sphere about the origin: u the longitude turn, v from the "
                                    "south pole (0) to the north (1)");
  sphere
      .def(py::init([](double r) { return Sphere<double>{positive(r, "radius")}; }),
           py::arg("radius") = 1.0)
      .def_readonly("radius", &Sphere<double>::radius);
  surface_methods(sphere);

  py::class_<Cylinder<double>> cylinder(m, "Cylinder", "Cylinder about z, 0 ≤ z ≤ height at v");
  cylinder
      .def(py::init([](double r, double h) {
             return Cylinder<double>{positive(r, "radius"), positive(h, "height")};
           }),
           py::arg("radius") = 1.0, py::arg("height") = 2.0)
      .def_readonly("radius", &Cylinder<double>::radius)
      .def_readonly("height", &Cylinder<double>::height);
  surface_methods(cylinder);

  py::class_<Cone<double>> cone(m, "Cone", "Cone about z with its apex at v = 1");
  cone.def(py::init([](double r, double h) {
             return Cone<double>{positive(r, "radius"), positive(h, "height")};
           }),
           py::arg("radius") = 1.0, py::arg("height") = 2.0)
      .def_readonly("radius", &Cone<double>::radius)
      .def_readonly("height", &Cone<double>::height);
  surface_methods(cone);

  py::class_<Torus<double>> torus(m, "Torus", "Torus about z: major radius R, minor radius r");
  torus
      .def(py::init([](double big_r, double r) {
             return Torus<double>{positive(big_r, "R"), positive(r, "r")};
           }),
           py::arg("R") = 3.0, py::arg("r") = 1.0)
      .def_readonly("R", &Torus<double>::major_radius)
      .def_readonly("r", &Torus<double>::minor_radius);
  surface_methods(torus);

  py::class_<BilinearPatch<double>> bilinear(m, "BilinearPatch",
                                             "Bilinear patch through p00, p10, p01, p11");
  bilinear.def(py::init([](py::handle a, py::handle b, py::handle c, py::handle d) {
                 return BilinearPatch<double>{vec3(a, "p00"), vec3(b, "p10"), vec3(c, "p01"),
                                              vec3(d, "p11")};
               }),
               py::arg("p00"), py::arg("p10"), py::arg("p01"), py::arg("p11"));
  surface_methods(bilinear);

  py::class_<BezierPatch<double>> bezier(m, "BezierPatch",
                                         "Bicubic Bézier patch; control_points[i, j] is P_ij "
                                         "(i along u, j along v)");
  bezier
      .def(py::init([](py::handle cp) {
             const Array<double> a = input<double>(cp, "control_points", {4, 3}, 4);
             BezierPatch<double> b;
             for (int i = 0; i < 4; ++i)
               for (int j = 0; j < 4; ++j) {
                 b.control[i][j] = Vec3<double>(a.at(i, j, 0), a.at(i, j, 1), a.at(i, j, 2));
                 if (!b.control[i][j].allFinite())
                   throw py::value_error("control_points: not finite");
               }
             return b;
           }),
           py::arg("control_points"))
      .def_static("example", &BezierPatch<double>::example,
                  "A gently curved patch whose Gaussian curvature changes sign");
  surface_methods(bezier);
}

}  // namespace dgtex::python
