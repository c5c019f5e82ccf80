#include "patches.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/mesh/tessellate.hpp"

namespace dgtex::render::detail {

namespace {

BilinearPatch<double> bilinear_of(const ObjectDesc& o) {
  BilinearPatch<double> b;
  if (o.control.size() == 4)
    b.p00 = o.control[0], b.p10 = o.control[1], b.p01 = o.control[2], b.p11 = o.control[3];
  return b;
}

BezierPatch<double> bezier_of(const ObjectDesc& o) {
  BezierPatch<double> b = BezierPatch<double>::example();
  if (o.control.size() == 16)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        b.control[std::size_t(i)][std::size_t(j)] = o.control[std::size_t(4 * i + j)];
  return b;
}

}  // namespace

SurfaceDerivatives<double> patch_derivatives(const ObjectDesc& o, double u, double v) {
  return o.kind == ObjectDesc::Kind::bilinear_patch ? bilinear_of(o).derivatives(u, v)
                                                    : bezier_of(o).derivatives(u, v);
}

Mesh patch_tessellation(const ObjectDesc& obj) {
  TessellateOptions open;
  open.periodic_u = false;
  return obj.kind == ObjectDesc::Kind::bilinear_patch ? tessellate(bilinear_of(obj), 16, 16, open)
                                                      : tessellate(bezier_of(obj), 48, 48, open);
}

bool refine_patch_hit(const ObjectDesc& obj, const Vec3<double>& o, const Vec3<double>& d,
                      Vec2<double>& uv, double& t) {
  Vec3<double> x(uv(0), uv(1), t);
  for (int it = 0; it < 16; ++it) {
    const SurfaceDerivatives<double> s = patch_derivatives(obj, x(0), x(1));
    const Vec3<double> f = s.position - (o + x(2) * d);
    const double scale = s.position.norm() + o.norm() + 1;
    if (f.norm() <= 1e-13 * scale) {
      if (x(0) < -1e-9 || x(0) > 1 + 1e-9 || x(1) < -1e-9 || x(1) > 1 + 1e-9) return false;
      uv = Vec2<double>(std::clamp(x(0), 0.0, 1.0), std::clamp(x(1), 0.0, 1.0));
      t = x(2);
      return true;
    }
    Mat3<double> j;  // row form: dF = [du dv dt]·J
    j << s.dpdu, s.dpdv, -d;
    const Eigen::PartialPivLU<Mat3<double>> lu(j.transpose());
    if (!(std::abs(lu.determinant()) > 0)) return false;
    x -= lu.solve(f.transpose()).transpose();
    if (!x.allFinite()) return false;
    x(0) = std::clamp(x(0), -0.25, 1.25), x(1) = std::clamp(x(1), -0.25, 1.25);
  }
  return false;
}

}  // namespace dgtex::render::detail
