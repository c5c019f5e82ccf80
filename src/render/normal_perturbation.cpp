#include "normal_perturbation.hpp"

#include <algorithm>

#include "dgtex/shading/luminance.hpp"
#include "dgtex/shading/specular_aa.hpp"

namespace dgtex::render::detail {

Vec3<double> perturbed_normal(const World& world, const SurfaceHit& hit, const TexCoords& tc,
                              const MaterialDesc& m, const FilterOptions& options,
                              const Vec3<double>& n, Mat3<double>* spread) {
  if (spread) spread->setZero();
  if (!tc.has_tangents) return n;
  const Vec3<double> xu = tc.tangents.row(0), xv = tc.tangents.row(1);
  const double area = xu.cross(xv).norm();
  if (m.bump >= 0 && area > 0) {
    // Blinn: p′ = p + h n ⇒ n′ ∝ n + (h_u (n × x_v) + h_v (x_u × n)) / |x_u × x_v|, with the
    // derivatives of the *filtered* height over the footprint (so bumps do not alias).
    const Texture& t = world.texture(m.bump);
    double step[2] = {0.5 / t.level_width(0), 0.5 / t.level_height(0)};
    if (tc.j.valid())
      for (int k = 0; k < 2; ++k)
        step[k] = std::max(step[k], tc.j.duv_dij.col(k).norm());
    double dh[2];
    for (int k = 0; k < 2; ++k) {
      Vec2<double> e = Vec2<double>::Zero();
      e(k) = step[k];
      const double hp = luminance(rgb(lookup(t, tc.uv + e, tc.j, options), t.channels()));
      const double hm = luminance(rgb(lookup(t, tc.uv - e, tc.j, options), t.channels()));
      dh[k] = m.bump_scale * (hp - hm) / (2 * step[k]);
    }
    const Vec3<double> np = n + (dh[0] * n.cross(xv) + dh[1] * xu.cross(n)) / area;
    return np.norm() > 0 ? Vec3<double>(np.normalized()) : n;
  }
  if (m.normal_map >= 0) {
    const Texture& t = world.texture(m.normal_map);
    const Color c = rgb(lookup(t, tc.uv, tc.j, options), t.channels()) * 2 - Color::Ones();
    const Mat23<double>& frame = m.mapping == Mapping::uv ? hit.shading_tangents : tc.tangents;
    Vec3<double> tu = frame.row(0) - frame.row(0).dot(n) * n;
    if (!(tu.norm() > 0)) return n;
    tu.normalize();
    // Mirrored UVs: a mesh's frame carries MikkTSpace's sign; elsewhere it is x_u × x_v's.
    const double sign = m.mapping == Mapping::uv && hit.tangent_sign != 0 ? hit.tangent_sign
                        : xu.cross(xv).dot(n) < 0                         ? -1
                                                                          : 1;
    const Vec3<double> tv = sign * n.cross(tu);
    const Vec3<double> np = c(0) * tu + c(1) * tv + c(2) * n;
    if (spread) {
      if (const Texture* moments = world.normal_moments(m.normal_map)) {
        const TextureSample sm = lookup(*moments, tc.uv, tc.j, options);
        const Mat2<double> cov = normal_map_covariance(
            Vec2<double>(c(0), c(1)), Vec3<double>(sm.value(0), sm.value(1), sm.value(2)));
        Mat23<double> t;
        t << tu, tv;
        *spread = t.transpose() * cov * t;
      }
    }
    return np.norm() > 0 ? Vec3<double>(np.normalized()) : n;
  }
  return n;
}

}  // namespace dgtex::render::detail
