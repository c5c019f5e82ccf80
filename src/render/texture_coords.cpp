#include "texture_coords.hpp"

#include <cmath>

#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/mapping/functional_maps.hpp"

namespace dgtex::render::detail {

namespace {

MapSample<double> map_sample(Mapping mapping, const Vec3<double>& x) {
  switch (mapping) {
    case Mapping::planar:
      return planar_map(x);
    case Mapping::cylindrical:
      return cylindrical_map(x);
    case Mapping::spherical:
      return spherical_map(x);
    default:
      return cube_map(x);
  }
}

}  // namespace

TexCoords texture_coords(const SurfaceHit& hit, const RayDifferentials<double>& at,
                         const MaterialDesc& m, const Mat3<double>& object_from_world,
                         const Wrap* wrap) {
  TexCoords tc;
  const Vec3<double>& x = hit.surface.position;
  tc.normal = m.mapping == Mapping::uv ? hit.surface.normal : hit.geometric_normal;
  if (m.mapping == Mapping::uv) {
    tc.uv = hit.uv;
    tc.has_tangents = hit.surface.valid() && hit.surface_uv;
    if (tc.has_tangents) {
      tc.tangents = hit.surface.tangents;
      tc.j = jacobian_at_hit(at, x, tc.normal, hit.surface.tangents);  // §8
    } else {
      tc.j.status = hit.surface.valid() ? Status::no_derivatives : hit.surface.status;
    }
  } else {
    const MapSample<double> ms = map_sample(m.mapping, hit.object_position);
    tc.uv = ms.uv;
    if (ms.valid()) {
      // World → object → (u,v): ∂(u,v)/∂x_world = L⁻¹ ∂(u,v)/∂x_object (row convention).
      const Mat32<double> duv_dx = object_from_world * ms.duv_dxyz;
      tc.j = jacobian_at_hit_by_map(at, x, tc.normal, duv_dx);  // §8, §11
      const MapTangents<double> mt = tangents_from_map(duv_dx, hit.shading_normal);
      tc.has_tangents = mt.valid();
      tc.tangents = mt.tangents;
    } else {
      tc.j.status = ms.status;
    }
  }
  // uv′ = uv·A + offset, A = uv_linear·diag(scale): J′ = J·A, and the tangents ∂x/∂(u,v)
  // (rows) become A⁻¹·T, since dx = d(u,v)·T = d(u,v)′·A⁻¹·T. A scene material's A is the
  // diagonal scale, applied per axis.
  if (m.uv_linear == Mat2<double>::Identity()) {
    tc.uv = tc.uv.cwiseProduct(m.uv_scale) + m.uv_offset;
    tc.j.duv_dij = tc.j.duv_dij * m.uv_scale.asDiagonal();
    for (int r = 0; r < 2; ++r)
      tc.tangents.row(r) /= m.uv_scale(r);
  } else {
    const Mat2<double> a = m.uv_linear * m.uv_scale.asDiagonal();
    tc.uv = tc.uv * a + m.uv_offset;
    tc.j.duv_dij = tc.j.duv_dij * a;
    const double det = a.determinant();
    if (std::isfinite(det) && std::abs(det) > 0)
      tc.tangents = a.inverse() * tc.tangents;
    else
      tc.has_tangents = false;
  }
  if (wrap)
    for (int k = 0; k < 2; ++k)
      tc.uv(k) = reduce_to_period(tc.uv(k), *wrap, [](double u) { return std::floor(u); });
  return tc;
}

TextureSample lookup(const Texture& t, const Vec2<double>& uv, const TextureJacobian<double>& j,
                     const FilterOptions& options) {
  return t.sample(uv.cast<float>(), make_footprint(j.cast<float>()), options);
}

Color rgb(const TextureSample& s, int channels) {
  if (channels <= 2) return Color::Constant(s.value(0));
  return Color(s.value(0), s.value(1), s.value(2));
}

}  // namespace dgtex::render::detail
