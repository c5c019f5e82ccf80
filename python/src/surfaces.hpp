// The built-in surfaces in either precision: Python holds each as its double instance, and a
// float32 call runs the float instance made from it.
#pragma once

#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "dgtex/geometry/parametric_surfaces.hpp"

namespace dgtex::python {

/// A surface's parameter that must be positive and finite, else ValueError naming it.
inline double positive(double x, const char* name) {
  if (!(x > 0) || !std::isfinite(x))
    throw pybind11::value_error(std::string(name) + ": expected a positive finite number, got " +
                                std::to_string(x));
  return x;
}

template <class S>
Plane<S> in_precision(const Plane<double>& p) {
  return {p.origin.cast<S>(), p.edge_u.cast<S>(), p.edge_v.cast<S>()};
}
template <class S>
Sphere<S> in_precision(const Sphere<double>& s) {
  return {S(s.radius)};
}
template <class S>
Cylinder<S> in_precision(const Cylinder<double>& c) {
  return {S(c.radius), S(c.height)};
}
template <class S>
Cone<S> in_precision(const Cone<double>& c) {
  return {S(c.radius), S(c.height)};
}
template <class S>
Torus<S> in_precision(const Torus<double>& t) {
  return {S(t.major_radius), S(t.minor_radius)};
}
template <class S>
BilinearPatch<S> in_precision(const BilinearPatch<double>& b) {
  return {b.p00.cast<S>(), b.p10.cast<S>(), b.p01.cast<S>(), b.p11.cast<S>()};
}
template <class S>
BezierPatch<S> in_precision(const BezierPatch<double>& b) {
  BezierPatch<S> out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      out.control[i][j] = b.control[i][j].template cast<S>();
  return out;
}

/// Calls f(surface) for a Python object that is one of the built-in surfaces, in precision S;
/// TypeError for anything else.
template <class S, class F>
decltype(auto) with_surface(pybind11::handle obj, F&& f) {
  namespace py = pybind11;
  if (py::isinstance<Plane<double>>(obj))
    return f(in_precision<S>(obj.cast<const Plane<double>&>()));
  if (py::isinstance<Sphere<double>>(obj))
    return f(in_precision<S>(obj.cast<const Sphere<double>&>()));
  if (py::isinstance<Cylinder<double>>(obj))
    return f(in_precision<S>(obj.cast<const Cylinder<double>&>()));
  if (py::isinstance<Cone<double>>(obj)) return f(in_precision<S>(obj.cast<const Cone<double>&>()));
  if (py::isinstance<Torus<double>>(obj))
    return f(in_precision<S>(obj.cast<const Torus<double>&>()));
  if (py::isinstance<BilinearPatch<double>>(obj))
    return f(in_precision<S>(obj.cast<const BilinearPatch<double>&>()));
  if (py::isinstance<BezierPatch<double>>(obj))
    return f(in_precision<S>(obj.cast<const BezierPatch<double>&>()));
  throw py::type_error(
      "surface: expected a dgtex surface (Plane, Sphere, Cylinder, Cone, Torus, "
      "BilinearPatch, BezierPatch), got " +
      std::string(py::str(py::type::of(obj).attr("__name__"))));
}

}  // namespace dgtex::python
