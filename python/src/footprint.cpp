// footprint/: J = ∂(u,v)/∂(i,j) at hits (§7, §8), footprint ellipses (§1.10) and the §13 norms.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "camera.hpp"
#include "dgtex/footprint/pixel_footprints.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/math/enum_names.hpp"
#include "dgtex/math/norms.hpp"

#include <limits>
#include <optional>
#include "footprint.hpp"
#include "surfaces.hpp"

namespace dgtex::python {

template <class S>
std::vector<TextureJacobian<S>> jacobians_of(py::handle j) {
  if (py::isinstance<Jacobians>(j)) {  // either precision: each cast to S
    std::vector<TextureJacobian<S>> out;
    std::visit(
        [&](const auto& p) {
          for (const auto& r : *p)
            out.push_back(r.template cast<S>());
        },
        j.cast<const Jacobians&>().records);
    return out;
  }
  if (py::isinstance<Footprints>(j)) {
    std::vector<TextureJacobian<S>> out;
    std::visit(
        [&](const auto& p) {
          for (const auto& r : *p)
            out.push_back(r.footprint.jacobian().template cast<S>());
        },
        j.cast<const Footprints&>().records);
    return out;
  }
  const Array<S> a = input<S>(j, "J", {2, 2});
  std::vector<TextureJacobian<S>> out(std::size_t(a.shape(0)));
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = jacobian_from_row(a.data() + 4 * k);
  return out;
}
template std::vector<TextureJacobian<float>> jacobians_of<float>(py::handle);
template std::vector<TextureJacobian<double>> jacobians_of<double>(py::handle);

namespace {

template <class S>
Jacobians at_hits(const Rays& rays_batch, const Neighborhoods& hits) {
  check_hits(rays_batch, hits);
  const auto& rays = rays_batch.get<S>();
  const auto& nb = hits.get<S>();
  Jacobians out = Jacobians::make<S>(rays.size());
  auto& j = out.get<S>();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < rays.size(); ++k)
      j[k] = nb[k].valid() ? jacobian_at_hit(rays[k], nb[k].position, nb[k].normal, nb[k].tangents)
                           : failed<TextureJacobian<S>>(nb[k].status);
  }
  return out;
}

template <class S>
Jacobians at_hits(const Rays& rays_batch, py::handle position, py::handle normal,
                  py::handle tangents) {
  const auto& rays = rays_batch.get<S>();
  const auto n = py::ssize_t(rays.size());
  const Array<S> x = input<S>(position, "position", {3}, n),
                 nn = input<S>(normal, "normal", {3}, n);
  const Array<S> t = input<S>(tangents, "tangents", {2, 3}, n);
  std::vector<Vec3<S>> xs, ns;
  std::vector<Mat23<S>> ts(rays.size());
  const auto xr = rows<Vec3<S>>(x, xs), nr = rows<Vec3<S>>(nn, ns);
  for (py::ssize_t k = 0; k < n; ++k)  // (N, 2, 3) C order is row-major, Mat23 column-major
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c)
        ts[std::size_t(k)](r, c) = t.at(k, r, c);
  Jacobians out = Jacobians::make<S>(rays.size());
  auto& j = out.get<S>();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < rays.size(); ++k)
      j[k] = jacobian_at_hit(rays[k], xr[k], nr[k], ts[k]);
  }
  return out;
}

template <class S>
Footprints footprints(py::handle j) {
  const std::vector<TextureJacobian<S>> in = jacobians_of<S>(j);
  Footprints out = Footprints::make<S>(in.size());
  auto& f = out.get<S>();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < in.size(); ++k) {
      f[k].footprint = make_footprint(in[k]);
      if (f[k].footprint.valid()) f[k].ellipse = f[k].footprint.ellipse();
    }
  }
  return out;
}

template <class S>
py::object pixel_footprints_of(const PyCamera& cam, py::handle surface, py::handle ij_obj,
                               py::handle uv_obj, bool with_neighborhoods) {
  const Array<S> ij = input<S>(ij_obj, "ij", {2});
  const Array<S> uv = input<S>(uv_obj, "uv", {2}, ij.shape(0));
  std::vector<PixelHit<S>> hits(std::size_t(ij.shape(0)));
  for (py::ssize_t k = 0; k < ij.shape(0); ++k)
    hits[std::size_t(k)] = {Vec2<S>(ij.at(k, 0), ij.at(k, 1)), Vec2<S>(uv.at(k, 0), uv.at(k, 1))};
  const CameraRays<S> rays = camera_rays(cam.in<S>());
  if (!rays.valid())
    throw py::value_error(std::string("camera: its rays are unusable (") +
                          std::string(to_string(rays.status)) + ")");
  Footprints out = Footprints::make<S>(hits.size());
  Neighborhoods nb = Neighborhoods::make<S>(with_neighborhoods ? hits.size() : 0);
  with_surface<S>(surface, [&](const auto& s) {
    py::gil_scoped_release unlocked;
    if (with_neighborhoods)
      pixel_footprints(rays, s, std::span<const PixelHit<S>>(hits), std::span(out.get<S>()),
                       std::span(nb.get<S>()));
    else
      pixel_footprints(rays, s, std::span<const PixelHit<S>>(hits), std::span(out.get<S>()));
    return 0;
  });
  if (with_neighborhoods) return py::make_tuple(out, nb);
  return py::cast(out);
}

/// A §13 measure of J by name: a Norm of kNormNames, or the two that are not norms but §13
/// lists — σ₂ and the seed's printed "L2" (2×2 only; NaN where its radicand is negative).
struct Measure {
  std::optional<Norm> norm;
  bool sigma2 = false, seed_l2 = false;
};

Measure measure_named(const std::string& kind) {
  if (const auto n = parse_name(kNormNames, kind)) return {*n};
  if (kind == "sigma2") return {std::nullopt, true, false};
  if (kind == "seed_printed_l2_incorrect") return {std::nullopt, false, true};
  std::string names;
  for (const auto& v : kNormNames)
    names += std::string(v.name) + ", ";
  throw py::value_error("kind: expected one of " + names +
                        "sigma2, seed_printed_l2_incorrect, got '" + kind + "'");
}

template <class S, class M>
S measure(const M& m, const Measure& kind) {
  if (kind.norm) return norm(m, *kind.norm);
  if (kind.sigma2) return sigma2(m);
  if constexpr (M::ColsAtCompileTime == 2)
    return seed_printed_l2_incorrect(Mat2<S>(m)).value_or(std::numeric_limits<S>::quiet_NaN());
  return std::numeric_limits<S>::quiet_NaN();
}

template <class S>
py::array norms(py::handle j_obj, const Measure& kind) {
  const py::array probe = py::array::ensure(j_obj);
  const bool solid = probe && probe.ndim() == 3 && probe.shape(2) == 3;
  if (solid && kind.seed_l2)
    throw py::value_error("kind: seed_printed_l2_incorrect is defined for (N, 2, 2) J only");
  const Array<S> j = solid ? input<S>(j_obj, "J", {2, 3}) : input<S>(j_obj, "J", {2, 2});
  const py::ssize_t n = j.shape(0);
  py::array_t<S> out(n);
  S* o = out.mutable_data();
  const S* d = j.data();
  {
    py::gil_scoped_release unlocked;
    for (py::ssize_t k = 0; k < n; ++k) {
      if (solid) {
        const Mat23<S> m = Eigen::Map<const Eigen::Matrix<S, 2, 3, Eigen::RowMajor>>(d + 6 * k);
        o[k] = measure<S>(m, kind);
      } else {
        const Mat2<S> m = Eigen::Map<const Eigen::Matrix<S, 2, 2, Eigen::RowMajor>>(d + 4 * k);
        o[k] = measure<S>(m, kind);
      }
    }
  }
  return out;
}

}  // namespace

void bind_footprint(py::module_& m) {
  BatchClass<TextureJacobian>(m, "Jacobians", "N texture Jacobians J = ∂(u,v)/∂(i,j) (§7, §8)")
      .field(
          "jacobian", [](const auto& r) -> const auto& { return r.duv_dij; },
          "(N, 2, 2) J: rows ∂(u,v)/∂i, ∂(u,v)/∂j ([du dv] = [di dj]·J)")
      .status([](const auto& r) { return r.status; })
      .done();
  BatchClass<PixelFootprint>(m, "Footprints",
                             "N footprints (§1.10): J and the ellipse, the image of the pixel's "
                             "inscribed disc (full diameters, the pixel being the unit square)")
      .field(
          "jacobian", [](const auto& r) -> const auto& { return r.footprint.duv_dij; },
          "(N, 2, 2) J = ∂(u,v)/∂(i,j)")
      .field(
          "major_diameter", [](const auto& r) -> const auto& { return r.ellipse.major_diameter; },
          "(N,) σ₁")
      .field(
          "minor_diameter", [](const auto& r) -> const auto& { return r.ellipse.minor_diameter; },
          "(N,) σ₂")
      .field(
          "major_axis", [](const auto& r) -> const auto& { return r.ellipse.major_axis; },
          "(N, 2) unit, texture space")
      .field(
          "minor_axis", [](const auto& r) -> const auto& { return r.ellipse.minor_axis; },
          "(N, 2) unit, ⊥ major_axis")
      .status([](const auto& r) { return r.footprint.status; })
      .done();

  m.def(
      "jacobian_at_hit",
      [](const Rays& rays, const Neighborhoods& hits) {
        return rays.float32() ? at_hits<float>(rays, hits) : at_hits<double>(rays, hits);
      },
      py::arg("rays"), py::arg("hits"),
      "J at each ray's hit (§8): the rays' differentials transferred to the hit point, slid onto "
      "the tangent plane and solved against the hit's tangents. hits: the Neighborhoods at the "
      "hit points.");
  m.def(
      "jacobian_at_hit",
      [](const Rays& rays, py::handle position, py::handle normal, py::handle tangents) {
        return rays.float32() ? at_hits<float>(rays, position, normal, tangents)
                              : at_hits<double>(rays, position, normal, tangents);
      },
      py::arg("rays"), py::arg("position"), py::arg("normal"), py::arg("tangents"),
      "The same from arrays: hit positions and unit normals (N, 3), tangents (N, 2, 3) rows "
      "x_u, x_v");
  m.def(
      "footprints",
      [](py::handle j) {
        const bool f32 = py::isinstance<Jacobians>(j)    ? j.cast<const Jacobians&>().float32()
                         : py::isinstance<Footprints>(j) ? j.cast<const Footprints&>().float32()
                                                         : is_float32(j);
        return f32 ? footprints<float>(j) : footprints<double>(j);
      },
      py::arg("J"),
      "The footprint ellipses (§1.10) of Jacobians: a Jacobians batch or an (N, 2, 2) array "
      "(rows ∂(u,v)/∂i, ∂(u,v)/∂j; a row with anything not finite is invalid)");
  m.def(
      "pixel_footprints",
      [](const PyCamera& camera, py::handle surface, py::handle ij, py::handle uv,
         bool with_neighborhoods) {
        return is_float32(ij)
                   ? pixel_footprints_of<float>(camera, surface, ij, uv, with_neighborhoods)
                   : pixel_footprints_of<double>(camera, surface, ij, uv, with_neighborhoods);
      },
      py::arg("camera"), py::arg("surface"), py::arg("ij"), py::arg("uv"),
      py::arg("neighborhoods") = false,
      "The footprint of every pixel ij (N, 2) whose camera ray hits the built-in surface at "
      "uv (N, 2): the batched §6 → §8 → §1.10 chain. With neighborhoods=True, also the "
      "Neighborhoods at the hits: (Footprints, Neighborhoods).");
  m.def(
      "norm",
      [](py::handle j, const std::string& kind) {
        const Measure n = measure_named(kind);
        return is_float32(j) ? norms<float>(j, n) : norms<double>(j, n);
      },
      py::arg("J"), py::arg("kind") = "sigma1",
      "‖J‖ of every (N, 2, 2) or (N, 2, 3) Jacobian under a §13 norm: 'L1', 'Linf', "
      "'heckbert', 'sigma1', 'area' (√|det|); and 'sigma2' (J's smaller singular value) and "
      "'seed_printed_l2_incorrect' (the seed's printed L2 formula, kept under a name that "
      "says so: formulas.md §13; 2×2 only, NaN where it is undefined)");
}

}  // namespace dgtex::python
