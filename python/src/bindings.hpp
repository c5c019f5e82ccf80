// The per-module binding functions module.cpp calls, and the batch classes shared between them.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "arrays.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/geometry/neighborhood.hpp"

namespace dgtex::python {

using Neighborhoods = Batch<Neighborhood>;
using Rays = Batch<RayDifferentials>;

void bind_geometry(py::module_& m);
void bind_camera(py::module_& m);
void bind_footprint(py::module_& m);
void bind_wavefront(py::module_& m);
void bind_texture(py::module_& m);
void bind_mesh(py::module_& m);
void bind_render(py::module_& m);
void bind_timing(py::module_& m);

/// ValueError unless `hits` holds one neighbourhood per ray of `rays`, in the rays' precision:
/// the check of every stage that takes rays at their hits (jacobian_at_hit, reflect, refract).
inline void check_hits(const Rays& rays, const Neighborhoods& hits) {
  if (rays.float32() != hits.float32()) throw py::value_error("hits: not in the precision of rays");
  if (hits.size() != rays.size())
    throw py::value_error("hits: " + std::to_string(hits.size()) + " neighbourhoods for " +
                          std::to_string(rays.size()) + " rays");
}

/// A Vec3 from a length-3 sequence or array (for parameters such as eye, origin): ValueError
/// naming `name` otherwise, and for anything not finite.
Vec3<double> vec3(py::handle obj, const char* name);

}  // namespace dgtex::python
