#include "dgtex/mesh/curvature.hpp"

#include <Eigen/Cholesky>
#include <unordered_map>

#include "dgtex/math/orthonormal_frame.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

namespace {

/// Meyer et al.'s mixed Voronoi area of each corner of a triangle.
std::array<double, 3> mixed_areas(const Vec3<double> p[3]) {
  const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  std::array<double, 3> cot, out;
  for (int k = 0; k < 3; ++k) {
    const Vec3<double> a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
    cot[k] = a.dot(b) / std::max(a.cross(b).norm(), 1e-300);
  }
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if (cot[k] < 0) {
      out[k] = area / 2;  // obtuse at this corner
    } else if (cot[i] < 0 || cot[j] < 0) {
      out[k] = area / 4;
    } else {  // Voronoi: (|p_k − p_i|² cot θ_j + |p_k − p_j|² cot θ_i) / 8
      out[k] = ((p[k] - p[i]).squaredNorm() * cot[j] + (p[k] - p[j]).squaredNorm() * cot[i]) / 8;
    }
  }
  return out;
}

}  // namespace

std::vector<VertexCurvature> vertex_curvatures(const Mesh& m) {
  const std::vector<Vec3<double>> normals =
      m.normals.size() == m.positions.size() ? m.normals : face_weighted_normals(m);
  // Weld by position: vertices split for UV seams share one curvature.
  struct KeyHash {
    std::size_t operator()(const std::array<double, 3>& k) const {
      std::size_t h = 0;
      for (double x : k)
        h = h * 1000003u ^ std::hash<double>{}(x);
      return h;
    }
  };
  std::unordered_map<std::array<double, 3>, int, KeyHash> slot_of;
  slot_of.reserve(m.positions.size());
  std::vector<int> slot(m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const auto& p = m.positions[v];
    slot[v] = slot_of.try_emplace({p(0), p(1), p(2)}, int(slot_of.size())).first->second;
  }
  const std::size_t slots = slot_of.size();
  std::vector<Vec3<double>> slot_normal(slots, Vec3<double>::Zero());
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    slot_normal[slot[v]] += normals[v];
  std::vector<Vec3<double>> e1(slots), e2(slots);
  for (std::size_t s = 0; s < slots; ++s) {
    slot_normal[s].normalize();
    orthonormal_frame(slot_normal[s], e1[s], e2[s]);
  }
  std::vector<Mat2<double>> acc(slots, Mat2<double>::Zero());
  std::vector<double> weight(slots, 0);

  for (const auto& t : m.triangles) {
    const Vec3<double> p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
    const Vec3<double> n[3] = {slot_normal[slot[t[0]]], slot_normal[slot[t[1]]],
                               slot_normal[slot[t[2]]]};
    const Vec3<double> fn_raw = (p[1] - p[0]).cross(p[2] - p[0]);
    if (!(fn_raw.norm() > 0)) continue;
    const Vec3<double> fn = fn_raw.normalized();
    const Vec3<double> ft = (p[1] - p[0]).normalized(), fb = fn.cross(ft);
    // Least squares over the three edges for the face's shape operator W (Δn = Δx W in the
    // face frame): unknowns (w00, w01, w11), two equations per edge.
    Eigen::Matrix<double, 6, 3> a = Eigen::Matrix<double, 6, 3>::Zero();
    Eigen::Matrix<double, 6, 1> r;
    for (int k = 0; k < 3; ++k) {
      const Vec3<double> e = p[(k + 2) % 3] - p[(k + 1) % 3];
      const Vec3<double> dn = n[(k + 2) % 3] - n[(k + 1) % 3];
      const double et = e.dot(ft), eb = e.dot(fb);
      a.row(2 * k) << et, eb, 0;
      a.row(2 * k + 1) << 0, et, eb;
      r(2 * k) = dn.dot(ft);
      r(2 * k + 1) = dn.dot(fb);
    }
    const Eigen::Vector3d w = (a.transpose() * a).ldlt().solve(a.transpose() * r);
    Mat2<double> wf;
    wf << w(0), w(1), w(1), w(2);
    const Mat2<double> d_face = -wf;  // this library's sign: κ = −dn·dx/dx·dx
    const std::array<double, 3> areas = mixed_areas(p);
    for (int k = 0; k < 3; ++k) {
      const int s = slot[t[k]];
      // Rotate the face frame onto the vertex's tangent plane (about fn × n_v), then express
      // the tensor in the vertex frame (e1, e2).
      const Vec3<double>& nv = slot_normal[s];
      Vec3<double> rt = ft, rb = fb;
      const Vec3<double> axis = fn.cross(nv);
      const double sin_a = axis.norm(), cos_a = fn.dot(nv);
      if (sin_a > 1e-12) {  // Rodrigues: x cos + (k × x) sin + k (k·x)(1 − cos), k = axis/sin
        const Vec3<double> k = axis / sin_a;
        auto rotate = [&](const Vec3<double>& x) {
          return Vec3<double>(x * cos_a + k.cross(x) * sin_a + k * (k.dot(x) * (1 - cos_a)));
        };
        rt = rotate(ft);
        rb = rotate(fb);
      }
      Mat2<double> pr;  // rows: e1, e2 in the rotated face frame
      pr << e1[s].dot(rt), e1[s].dot(rb), e2[s].dot(rt), e2[s].dot(rb);
      acc[s] += areas[k] * (pr * d_face * pr.transpose());
      weight[s] += areas[k];
    }
  }

  std::vector<VertexCurvature> per_slot(slots);
  for (std::size_t s = 0; s < slots; ++s) {
    if (!(weight[s] > 0)) continue;
    const Mat2<double> d = acc[s] / weight[s];
    const SymmetricEigen2<double> e = symmetric_eigen2(d(0, 0), (d(0, 1) + d(1, 0)) / 2, d(1, 1));
    VertexCurvature& c = per_slot[s];
    c.kappa1 = e.lambda1, c.kappa2 = e.lambda2;
    c.direction1 = e.v1(0) * e1[s] + e.v1(1) * e2[s];
    c.direction2 = slot_normal[s].cross(c.direction1);
    c.mean = (c.kappa1 + c.kappa2) / 2;
    c.gaussian = c.kappa1 * c.kappa2;
    c.valid = std::isfinite(c.kappa1) && std::isfinite(c.kappa2);
  }
  std::vector<VertexCurvature> out(m.positions.size());
  for (std::size_t v = 0; v < out.size(); ++v)
    out[v] = per_slot[slot[v]];
  return out;
}

}  // namespace dgtex
