#include "dgtex/mesh/tangents.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "dgtex/math/orthonormal_frame.hpp"
#include "dgtex/math/small_matrix.hpp"
#include "vertex_normals.hpp"

namespace dgtex {

FaceTangents face_derivatives(const Vec2<double> uv[3], const Vec3<double> f[3]) {
  FaceTangents out;
  Mat2<double> du;  // rows (u0 − u2, v0 − v2), (u1 − u2, v1 − v2)
  du << uv[0] - uv[2], uv[1] - uv[2];
  Mat23<double> df;
  df << f[0] - f[2], f[1] - f[2];
  const auto inv = inverse(du);  // §2: ∂f/∂(u,v) = ΔU⁻¹ ΔF
  if (!inv || !df.allFinite()) {
    out.status = Status::singular;  // zero-area (collinear) UVs
    return out;
  }
  out.dpduv = *inv * df;
  if (!out.dpduv.allFinite()) out.dpduv.setZero(), out.status = Status::non_finite_result;
  return out;
}

FaceTangents face_tangents(const Vec3<double> p[3], const Vec2<double> uv[3]) {
  return face_derivatives(uv, p);  // [x_u; x_v] = ΔU⁻¹ ΔP
}

namespace {

/// The seed's correction t′ = |t|²/|n×t|² (n×t)×n: ⊥ n with t′·t = |t|².
bool correct(Vec3<double>& t, const Vec3<double>& n) {
  const Vec3<double> nt = n.cross(t);
  const double denom = nt.squaredNorm();
  if (!(denom > 1e-24 * t.squaredNorm()) || !(t.squaredNorm() > 0)) return false;  // t ∥ n
  t = t.squaredNorm() / denom * nt.cross(n);
  return true;
}

/// The corner angles of a triangle, robust for thin ones: θ_k = atan2(|e1 × e2|, e1·e2), where
/// |e1 × e2| = 2·area is the same at every corner, and θ_2 = π − θ_0 − θ_1.
std::array<double, 3> corner_angles(const Vec3<double> p[3], double twice_area) {
  const double a0 = std::atan2(twice_area, (p[1] - p[0]).dot(p[2] - p[0]));
  const double a1 = std::atan2(twice_area, (p[2] - p[1]).dot(p[0] - p[1]));
  return {a0, a1, std::max(0.0, std::numbers::pi - a0 - a1)};
}

}  // namespace

std::vector<VertexTangent> vertex_tangents(const Mesh& m) {
  std::vector<Vec3<double>> computed_normals;
  const std::vector<Vec3<double>>& normals = detail::vertex_normals(m, computed_normals);
  // Per vertex: the weighted sums of the faces' unit directions (rows û, v̂) and, apart, of
  // their lengths — so that a long x_u of one face does not outvote the directions of the
  // others, as MikkTSpace also averages unit directions — and the total weight.
  std::vector<Mat23<double>> acc(m.positions.size(), Mat23<double>::Zero());
  std::vector<Vec2<double>> lengths(m.positions.size(), Vec2<double>::Zero());
  std::vector<double> weight(m.positions.size(), 0);
  if (m.uvs.size() == m.positions.size()) {
    for (const auto& t : m.triangles) {
      const Vec3<double> p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
      const Vec2<double> uv[3] = {m.uvs[t[0]], m.uvs[t[1]], m.uvs[t[2]]};
      const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
      if (!(twice_area > 0)) continue;  // zero area
      const FaceTangents f = face_tangents(p, uv);
      if (f.status != Status::ok) continue;
      const std::array<double, 3> w = corner_angles(p, twice_area);
      const Vec2<double> len(f.dpduv.row(0).norm(), f.dpduv.row(1).norm());
      if (!(len(0) > 0) || !(len(1) > 0)) continue;
      Mat23<double> unit;
      unit << f.dpduv.row(0) / len(0), f.dpduv.row(1) / len(1);
      for (int k = 0; k < 3; ++k) {
        acc[t[k]] += w[k] * unit;
        lengths[t[k]] += w[k] * len;
        weight[t[k]] += w[k];
      }
    }
  }
  std::vector<VertexTangent> out(m.positions.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    VertexTangent& t = out[v];
    const Vec3<double>& n = normals[v];
    bool ok = weight[v] > 0;
    if (ok) {
      // The mean unit direction, at the mean length.
      const double nu = acc[v].row(0).norm(), nv = acc[v].row(1).norm();
      t.dpdu = acc[v].row(0) * (lengths[v](0) / weight[v] / nu);
      t.dpdv = acc[v].row(1) * (lengths[v](1) / weight[v] / nv);
      ok = correct(t.dpdu, n) && correct(t.dpdv, n);
      t.sign = n.cross(t.dpdu).dot(t.dpdv) < 0 ? -1 : 1;
    }
    if (!ok || !t.dpdu.allFinite() || !t.dpdv.allFinite()) {
      t.fallback = true, t.sign = 1;
      orthonormal_frame(n, t.dpdu, t.dpdv);
    }
  }
  return out;
}

Vec4<double> mikktspace_layout(const VertexTangent& t) {
  const Vec3<double> u = t.dpdu.normalized();
  return Vec4<double>(u(0), u(1), u(2), t.sign);
}

}  // namespace dgtex
