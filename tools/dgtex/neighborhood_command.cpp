#include "neighborhood_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "dgtex/geometry/implicit_surfaces.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace dgtex::cli {

namespace {

const std::vector<std::string> kParametric = {"plane", "sphere",   "cylinder", "cone",
                                              "torus", "bilinear", "bezier"};
const std::vector<std::string> kImplicit = {"implicit-sphere", "implicit-ellipsoid",
                                            "implicit-torus"};

/// A row vector as a JSON array; a matrix as an array of its rows.
template <class Derived>
nlohmann::ordered_json rows(const Eigen::MatrixBase<Derived>& m) {
  auto row = [&](Eigen::Index r) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      out.push_back(static_cast<double>(m(r, c)));
    return out;
  };
  if (m.rows() == 1) return row(0);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    out.push_back(row(r));
  return out;
}

template <class S>
nlohmann::ordered_json to_json(const Neighborhood<S>& nb) {
  nlohmann::ordered_json j;
  j["status"] = std::string(to_string(nb.status));
  j["valid"] = nb.valid();
  j["position"] = rows(nb.position);
  j["uv"] = rows(nb.uv);
  j["normal"] = rows(nb.normal);
  j["normal_source"] = nb.normal_source == NormalSource::gradient ? "gradient" : "tangent_cross";
  j["flipped"] = nb.flipped;
  j["tangents"] = {{"dpdu", rows(nb.tangents.row(0))}, {"dpdv", rows(nb.tangents.row(1))}};
  j["hessian"] = {{"d2pdu2", rows(nb.hessian[0])},
                  {"d2pdudv", rows(nb.hessian[1])},
                  {"d2pdv2", rows(nb.hessian[2])}};
  j["metric"] = rows(nb.metric);
  j["curvature"] = rows(nb.curvature);
  j["gaussian_curvature"] = static_cast<double>(nb.gaussian_curvature);
  j["mean_curvature"] = static_cast<double>(nb.mean_curvature);
  j["principal_curvatures"] = {static_cast<double>(nb.kappa1), static_cast<double>(nb.kappa2)};
  j["principal_directions"] = {rows(nb.direction1), rows(nb.direction2)};
  return j;
}

template <class S>
Neighborhood<S> compute(const NeighborhoodOptions& o) {
  const S u = static_cast<S>(o.u), v = static_cast<S>(o.v);
  const std::string& s = o.surface;
  if (s == "plane") return neighborhood(Plane<S>{}, u, v);
  if (s == "sphere") return neighborhood(Sphere<S>{}, u, v);
  if (s == "cylinder") return neighborhood(Cylinder<S>{}, u, v);
  if (s == "cone") return neighborhood(Cone<S>{}, u, v);
  if (s == "torus") return neighborhood(Torus<S>{}, u, v);
  if (s == "bilinear") return neighborhood(BilinearPatch<S>{}, u, v);
  if (s == "bezier") return neighborhood(BezierPatch<S>::example(), u, v);
  // Implicit: the point given, or the point of the parametric twin at (u,v).
  auto point = [&](Vec3<S> on_surface) {
    return o.point.size() == 3 ? Vec3<S>(static_cast<S>(o.point[0]), static_cast<S>(o.point[1]),
                                         static_cast<S>(o.point[2]))
                               : on_surface;
  };
  if (s == "implicit-sphere")
    return implicit_neighborhood(ImplicitSphere<S>{},
                                 point(Sphere<S>{}.derivatives(u, v).position));
  if (s == "implicit-torus")
    return implicit_neighborhood(ImplicitTorus<S>{}, point(Torus<S>{}.derivatives(u, v).position));
  // Ellipsoid (3, 2, 1): the unit sphere's point scaled by the semi-axes.
  const ImplicitEllipsoid<S> e{};
  const Vec3<S> on = Sphere<S>{}.derivatives(u, v).position.cwiseProduct(e.semi_axes);
  return implicit_neighborhood(e, point(on));
}

}  // namespace

CLI::App* add_neighborhood_command(CLI::App& app, NeighborhoodOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "neighborhood", "Print the differential-geometric neighbourhood of a surface point as JSON");
  std::vector<std::string> all = kParametric;
  all.insert(all.end(), kImplicit.begin(), kImplicit.end());
  cmd->add_option("-s,--surface", o.surface, "Built-in surface")
      ->check(CLI::IsMember(all))
      ->capture_default_str();
  cmd->add_option("-u,--u", o.u, "Parameter u in [0,1]")->capture_default_str();
  cmd->add_option("-v,--v", o.v, "Parameter v in [0,1]")->capture_default_str();
  cmd->add_option("--point", o.point,
                  "Implicit surfaces: the point x y z (default: the surface point at (u,v))")
      ->expected(3);
  cmd->add_option("--precision", o.precision, "Scalar type")
      ->check(CLI::IsMember({"float", "double"}))
      ->capture_default_str();
  return cmd;
}

int run_neighborhood(const NeighborhoodOptions& o) {
  nlohmann::ordered_json j;
  bool valid = false;
  if (o.precision == "float") {
    const auto nb = compute<float>(o);
    j = to_json(nb), valid = nb.valid();
  } else {
    const auto nb = compute<double>(o);
    j = to_json(nb), valid = nb.valid();
  }
  j["surface"] = o.surface;
  j["precision"] = o.precision;
  std::cout << j.dump(2) << '\n';
  if (!valid) {
    std::cerr << "dgtex neighborhood: " << o.surface << " at u=" << o.u << " v=" << o.v
              << ": invalid neighbourhood (" << j["status"].get<std::string>() << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace dgtex::cli
