#include "dgtex/mesh/triangle_hit.hpp"

#include "dgtex/mesh/tangents.hpp"

namespace dgtex {

TriangleFrame triangle_frame(const std::array<Vec3<double>, 3>& p,
                             const std::array<Vec3<double>, 3>& n,
                             const std::array<Vec2<double>, 3>* uv) {
  TriangleFrame f;
  const Vec3<double> c = (p[1] - p[0]).cross(p[2] - p[0]);
  if (c.norm() > 0) f.normal = c.normalized();
  if (uv) {
    const FaceTangents t = face_derivatives(uv->data(), p.data());  // §2
    const FaceTangents dn = face_derivatives(uv->data(), n.data());
    if (t.status == Status::ok && dn.status == Status::ok) {
      f.tangents = t.dpduv;
      f.dnormal = dn.dpduv;
      f.uv_parameters = true;
      return f;
    }
  }
  // Barycentric parameters: x = p0 + b1 (p1 − p0) + b2 (p2 − p0), and N likewise.
  f.tangents << p[1] - p[0], p[2] - p[0];
  f.dnormal << n[1] - n[0], n[2] - n[0];
  return f;
}

TriangleHit triangle_hit(const TriangleFrame& f, const std::array<Vec3<double>, 3>& p,
                         const std::array<Vec3<double>, 3>& n,
                         const std::array<Vec2<double>, 3>* uv, double b1, double b2) {
  const double b0 = 1 - b1 - b2;
  const Vec3<double> x = b0 * p[0] + b1 * p[1] + b2 * p[2];
  const Vec3<double> big_n = b0 * n[0] + b1 * n[1] + b2 * n[2];
  const double len = big_n.norm();
  TriangleHit h;
  h.shading_normal = len > 0 ? Vec3<double>(big_n / len) : f.normal;
  // d(N/|N|) = dN (I − n̂ᵀ n̂)/|N| (row vectors).
  const Mat3<double> project =
      Mat3<double>::Identity() - h.shading_normal.transpose() * h.shading_normal;
  const Mat23<double> dn =
      len > 0 ? Mat23<double>(f.dnormal * project / len) : Mat23<double>::Zero();
  if (uv) h.uv = b0 * (*uv)[0] + b1 * (*uv)[1] + b2 * (*uv)[2];
  const Vec2<double> params = f.uv_parameters ? h.uv : Vec2<double>(b1, b2);
  h.surface = neighborhood_from_normal_field(x, params, f.tangents, dn, h.shading_normal);
  return h;
}

}  // namespace dgtex
