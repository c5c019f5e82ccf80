// dgtex._core: the library's public stages for Python (docs/python.md). One file per module of
// the library, in the order of the data path; python/dgtex/__init__.py re-exports them.
#include <pybind11/pybind11.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "dgtex/math/status.hpp"
#include "dgtex/render/footprint_model.hpp"
#include "dgtex/version.hpp"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace dgtex;
  m.doc() = "dgtex's C++ stages; import dgtex, not this module";
  m.attr("__version__") = dgtex::version;
  py::dict names;  // (the table lists every Status in order: tests/math/status_test.cpp)
  for (const auto& [name, value] : kStatusNames)
    names[py::str(std::string(name))] = int(value);
  m.attr("_status_codes") = names;
  py::dict phrases;
  for (const auto& [name, value] : kStatusNames)
    phrases[py::int_(int(value))] = std::string(to_string(value));
  m.attr("_status_phrases") = phrases;
  py::tuple footprints(render::kFootprintModelNames.size());  // dgtex.FOOTPRINTS
  for (std::size_t k = 0; k < render::kFootprintModelNames.size(); ++k)
    footprints[k] = std::string(render::kFootprintModelNames[k].name);
  m.attr("_footprint_names") = footprints;
  m.def("_conversions", &python::conversions,
        "How many input arrays were converted (dtype, layout or alignment) since import");
  python::bind_geometry(m);
  python::bind_camera(m);
  python::bind_footprint(m);
  python::bind_wavefront(m);
  python::bind_texture(m);
  python::bind_mesh(m);
  python::bind_render(m);
  python::bind_timing(m);
}
