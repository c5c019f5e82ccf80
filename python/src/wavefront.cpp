// wavefront/: ray differentials through mirrors and glass (§12, Igehy's form).
#include "bindings.hpp"
#include "dgtex/wavefront/interface.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"

namespace dgtex::python {

namespace {

template <class S>
Rays advance_all(const Rays& in_batch, py::handle t_obj) {
  const auto& in = in_batch.get<S>();
  const auto n = py::ssize_t(in.size());
  const py::array probe = py::array::ensure(t_obj);
  const bool scalar = probe && probe.ndim() == 0;
  const Array<S> t = scalar ? Array<S>() : input<S>(t_obj, "t", {}, n);
  const S t0 = scalar ? probe.cast<S>() : S(0);
  Rays out = Rays::make<S>(in.size());
  auto& o = out.get<S>();
  {
    py::gil_scoped_release unlocked;
    for (py::ssize_t k = 0; k < n; ++k)
      o[std::size_t(k)] = advance(in[std::size_t(k)], scalar ? t0 : t.data()[k]);
  }
  return out;
}

/// reflect or refract each ray at its hit's neighbourhood (the ray already at the hit).
template <class S, class Event>
Rays at_interfaces(const Rays& rays_batch, const Neighborhoods& hits, Event event) {
  check_hits(rays_batch, hits);
  const auto& rays = rays_batch.get<S>();
  const auto& nb = hits.get<S>();
  Rays out = Rays::make<S>(rays.size());
  auto& o = out.get<S>();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < rays.size(); ++k)
      o[k] = event(rays[k], facing_interface(nb[k], rays[k].direction));
  }
  return out;
}

void check_eta(double eta, const char* name) {
  if (!(eta > 0) || !std::isfinite(eta))
    throw py::value_error(std::string(name) + ": expected a positive refractive index");
}

}  // namespace

void bind_wavefront(py::module_& m) {
  m.def(
      "advance",
      [](const Rays& rays, py::handle t) {
        return rays.float32() ? advance_all<float>(rays, t) : advance_all<double>(rays, t);
      },
      py::arg("rays"), py::arg("t"),
      "The rays moved a distance t (a number or (N,)) along themselves: o + t·d and "
      "X + t·Dd (§6's transfer)");
  m.def(
      "reflect",
      [](const Rays& rays, const Neighborhoods& hits) {
        const auto event = [](const auto& r, const auto& s) { return reflect(r, s); };
        return rays.float32() ? at_interfaces<float>(rays, hits, event)
                              : at_interfaces<double>(rays, hits, event);
      },
      py::arg("rays"), py::arg("hits"),
      "Mirror reflection of ray differentials (§12) at the hits' neighbourhoods; the rays must "
      "already be at their hits (dgtex.advance). The normal is turned to face each ray.");
  m.def(
      "refract",
      [](const Rays& rays, const Neighborhoods& hits, double eta_i, double eta_t) {
        check_eta(eta_i, "eta_i");
        check_eta(eta_t, "eta_t");
        if (rays.float32()) {
          const auto event = [=](const auto& r, const auto& s) {
            return refract(r, s, float(eta_i), float(eta_t));
          };
          return at_interfaces<float>(rays, hits, event);
        }
        const auto event = [=](const auto& r, const auto& s) {
          return refract(r, s, eta_i, eta_t);
        };
        return at_interfaces<double>(rays, hits, event);
      },
      py::arg("rays"), py::arg("hits"), py::arg("eta_i"), py::arg("eta_t"),
      "Refraction of ray differentials (§12) from index eta_i into eta_t at the hits; total "
      "internal reflection is a status, not an exception.");
}

}  // namespace dgtex::python
