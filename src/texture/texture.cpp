// The one-lookup filters and their dispatch (texture.hpp); the pyramid, the summed-area table,
// EWA and the batched lookups have files of their own.
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/math/finite.hpp"
#include "texel_kernels.hpp"

namespace dgtex {

using namespace texture_detail;

Eigen::Array4f Texture::bilinear(int l, float u, float v) const {
  if (udim_) throw std::logic_error("Texture::bilinear: a UDIM set has no texels of its own");
  const BilinearCoords q =
      bilinear_coords(level_width_[std::size_t(l)], level_height_[std::size_t(l)], u, v);
  Eigen::Array4f out;
  if (!cached_ && bilinear_inside(view_of(levels_[std::size_t(l)]), q, out)) return out;
  // Near or beyond an edge (or in a cache): through the wrap mode. Coordinates this far out
  // have no texel precision left; clamping them keeps the int conversion defined.
  const int x0 = int(std::clamp(q.fx0, -1e9f, 1e9f)), y0 = int(std::clamp(q.fy0, -1e9f, 1e9f));
  if (cached_) {
    const Region r = region(l, x0, y0, x0 + 1, y0 + 1);  // a tile or a wrapped 2×2 patch
    BilinearCoords local = q;
    local.fx0 = float(x0 - r.view.x0), local.fy0 = float(y0 - r.view.y0);
    if (bilinear_inside(r.view, local, out)) return out;
  }
  return lerp(lerp(texel(l, x0, y0), texel(l, x0 + 1, y0), q.tx),
              lerp(texel(l, x0, y0 + 1), texel(l, x0 + 1, y0 + 1), q.tx), q.ty);
}

Eigen::Array4f Texture::trilinear(float u, float v, float lod) const {
  lod = std::clamp(lod, 0.0f, float(levels() - 1));
  const int l0 = int(std::floor(lod));
  const int l1 = std::min(l0 + 1, levels() - 1);
  const float t = lod - float(l0);
  Eigen::Array4f a, b;
  if (cached_) {
    a = bilinear(l0, u, v);
    return t > 0 ? lerp(a, bilinear(l1, u, v), t) : a;
  }
  const LevelView i0 = view_of(levels_[std::size_t(l0)]), i1 = view_of(levels_[std::size_t(l1)]);
  if (!bilinear_inside(i0, bilinear_coords(float(i0.width), float(i0.height), u, v), a))
    a = bilinear(l0, u, v);
  if (!(t > 0)) return a;  // a whole-number LOD (0: magnified) reads one level
  if (!bilinear_inside(i1, bilinear_coords(float(i1.width), float(i1.height), u, v), b))
    b = bilinear(l1, u, v);
  return lerp(a, b, t);
}

TextureSample Texture::sample(Vec2<float> uv, const TextureJacobian<float>& j,
                              const FilterOptions& o) const {
  TextureSample s;
  if (udim_) return udim_sample(uv, j, o);
  if (level_width_.empty() || !all_finite<float>(uv)) {
    s.status = Status::non_finite_input;
    return s;
  }
  // Into one period (repeat: exact, x − ⌊x⌋ has no rounding; mirror: two), or near the texture
  // (clamp, black: everything farther out reads the edge or black anyway), so that texel
  // coordinates stay far inside int range whatever (u, v) a renderer passes.
  auto reduce = [](float x, Wrap wrap) {
    const float r = reduce_to_period(x, wrap, [](float y) { return std::floor(y); });
    return periodic(wrap) ? r : std::clamp(r, -2.0f, 3.0f);
  };
  const float u = reduce(uv(0), wrap_u_), v = reduce(uv(1), wrap_v_);
  const int width = level_width(0), height = level_height(0);
  if (o.filter == Filter::nearest) {
    s.value = texel(0, int(std::floor(u * width)), int(std::floor((1 - v) * height)));
    return s;
  }
  if (o.filter == Filter::bilinear) {
    s.value = bilinear(0, u, v);
    return s;
  }
  if (!j.valid() || !all_finite<float>(j.duv_dij)) {  // explicit fallback, never a zero footprint
    s.status = Status::no_derivatives;
    s.value = bilinear(0, u, v);
    return s;
  }
  const Mat2<float> jt = jacobian_in_texels(j.duv_dij, width, height);
  // The sat filter needs level 0's summed-area table in memory: a cached texture has EWA.
  const Filter filter = o.filter == Filter::sat && cached_ ? Filter::ewa : o.filter;
  switch (filter) {
    case Filter::trilinear: {
      s.lod = std::max(0.0f, std::log2(std::max(texel_norm(jt, o.norm), 1e-30f)) + o.lod_bias);
      s.value = trilinear(u, v, s.lod);
      break;
    }
    case Filter::anisotropic: {
      Footprint<float> f;
      f.duv_dij = jt;
      f.status = Status::ok;
      const Ellipse<float> e = f.ellipse();  // diameters in texels
      const float minor = std::max(e.minor_diameter, e.major_diameter / o.max_anisotropy);
      const int probes = std::max(1, int(std::ceil(e.major_diameter / std::max(minor, 1e-30f))));
      s.lod = std::max(0.0f, std::log2(std::max(minor, 1e-30f)) + o.lod_bias);
      // Probes spread over the major diameter, converted back to (u, v).
      const Vec2<float> axis(e.major_axis(0) / width, -e.major_axis(1) / height);
      Eigen::Array4f acc = Eigen::Array4f::Zero();
      for (int k = 0; k < probes; ++k) {
        const float t = ((k + 0.5f) / probes - 0.5f) * e.major_diameter;
        acc += trilinear(u + t * axis(0), v + t * axis(1), s.lod);
      }
      s.value = acc / float(probes);
      break;
    }
    case Filter::sat: {
      // §1.11's rectangle, at least one texel wide, centred on (u, v).
      const float dx = std::max(1.0f, std::abs(jt(0, 0)) + std::abs(jt(1, 0)));
      const float dy = std::max(1.0f, std::abs(jt(0, 1)) + std::abs(jt(1, 1)));
      const double cx = double(u) * width, cy = (1 - double(v)) * height;
      s.value = box_average(cx - dx / 2, cy - dy / 2, cx + dx / 2, cy + dy / 2);
      s.lod = std::log2(std::max(dx, dy));
      break;
    }
    case Filter::ewa:
      s.value = ewa(u, v, jt, o, s.lod);
      break;
    default:
      break;
  }
  return s;
}

}  // namespace dgtex
