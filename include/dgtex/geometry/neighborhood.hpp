// The differential-geometric neighbourhood of a surface point (seed §1.1–1.9, §1.18).
//
// A Neighborhood holds every field of the seed's SurfaceNeighborhood struct that belongs to the
// surface itself, and what §3 and §12 need beyond it: mean curvature, principal curvatures and
// their directions, the normal's orientation, and a validity status. Screen-dependent fields
// (Jacobians, footprints) belong to the footprint module.
//
// Sign and orientation conventions: see dgtex/math/conventions.hpp (κ > 0 bends towards n).
#pragma once

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "dgtex/geometry/surface_derivatives.hpp"
#include "dgtex/math/conventions.hpp"
#include "dgtex/math/status.hpp"

namespace dgtex {

/// Which rule produced the normal (§1.2; the two can disagree on the same surface).
enum class NormalSource {
  tangent_cross,  ///< n = x_u × x_v / |x_u × x_v| (parametric surfaces)
  gradient,       ///< n = ∇f / |∇f| (implicit surfaces)
};

template <class S>
struct Neighborhood {
  Vec3<S> position = Vec3<S>::Zero();    ///< the surface point x
  Vec3<S> normal = Vec3<S>::Zero();      ///< unit normal n (§1.2)
  Vec2<S> uv = Vec2<S>::Zero();          ///< the parametrization (u,v) (§1.3)
  Mat23<S> tangents = Mat23<S>::Zero();  ///< T = ∂(x,y,z)/∂(u,v): rows x_u, x_v (§1.4)
  /// {x_uu, x_uv, x_vv}: rows 1, 2, 4 of the 4×3 Hessian (§1.5; the dropped row x_vu = x_uv)
  Vec3<S> hessian[3] = {Vec3<S>::Zero(), Vec3<S>::Zero(), Vec3<S>::Zero()};
  Mat2<S> metric = Mat2<S>::Zero();      ///< G = T Tᵀ, first fundamental form (§1.6)
  Mat2<S> curvature = Mat2<S>::Zero();   ///< D = n·H, second fundamental form (§1.7)
  S gaussian_curvature = S(0);           ///< K = det D / det G = κ1 κ2 (§1.8)
  S mean_curvature = S(0);               ///< H = ½ tr(G⁻¹ D) = (κ1 + κ2)/2
  S kappa1 = S(0);                       ///< larger principal curvature
  S kappa2 = S(0);                       ///< smaller principal curvature (κ1 ≥ κ2)
  Vec3<S> direction1 = Vec3<S>::Zero();  ///< unit 3-D principal direction of κ1
  Vec3<S> direction2 = Vec3<S>::Zero();  ///< unit 3-D principal direction of κ2 = n × direction1
  NormalSource normal_source = NormalSource::tangent_cross;
  bool flipped = false;  ///< the normal was reversed from its source's rule (flip_orientation)
  Status status = Status::ok;  ///< anything but ok: only position and uv are meaningful,
                               ///< every other field is zero (never NaN)

  bool valid() const { return status == Status::ok; }
};

/// The neighbourhood of a parametric surface point from its derivatives (§1.2–1.8).
/// Invalid (with a reason) when an input is not finite, or x_u × x_v vanishes to working
/// precision relative to |x_u|, |x_v| (poles, apexes, collapsed edges).
template <class S>
Neighborhood<S> neighborhood_from_derivatives(const SurfaceDerivatives<S>& d, Vec2<S> uv);

/// Any surface type with `SurfaceDerivatives<S> derivatives(S u, S v) const`.
template <class Surface, class S>
Neighborhood<S> neighborhood(const Surface& surface, S u, S v) {
  return neighborhood_from_derivatives(surface.derivatives(u, v), Vec2<S>(u, v));
}

/// The neighbourhoods of N = block_size<S> points at once, point k from the derivatives in
/// lane k of `d` at (u[k], v[k]); writes out[0, count) (count ≤ N; lanes ≥ count are ignored).
/// The same kernel as neighborhood_from_derivatives, run across the block with SIMD: each
/// result equals the one-point call's — status for status, and value for value to rounding
/// (bit for bit on the default build, which has no FMA contraction).
template <class S>
void neighborhoods_from_derivatives(const DerivativeBlock<S, block_size<S>>& d,
                                    const S (&u)[block_size<S>], const S (&v)[block_size<S>],
                                    int count, Neighborhood<S>* out);

namespace detail {
/// The batched calls' output check: std::length_error, never an overrun.
inline void check_room(const char* what, std::size_t need, std::size_t room) {
  if (room < need)
    throw std::length_error(std::string(what) + ": " + std::to_string(need) +
                            " points but room for " + std::to_string(room));
}

/// Whether neighborhoods_from_derivatives() writes a full block out by transposed tiles (AVX2
/// or SSE2, by the SIMD level): on x86-64 when Neighborhood<S> is laid out as the tiles were
/// compiled for (checked once at run time; otherwise the same values go out field by field,
/// slower). For tests and benchmarks.
template <class S>
bool tiled_write_out();
}  // namespace detail

/// The neighbourhood at every uv[k] into out[k] (std::length_error if out is shorter than uv; S is
/// deduced from `out`, e.g. std::span(a_vector), and uv converts from any contiguous range),
/// block_size<S> points at a time: the surface's derivatives through fill_derivatives() (its own
/// block evaluation, e.g. vectorised sines and cosines, when it has one), then the batched kernel.
/// Equal to neighborhood(surface, u, v) per point up to the surface's block evaluation (the
/// built-ins' vectorised sin/cos differ from std::sin/cos by an ulp or two).
template <class Surface, class S>
void neighborhoods(const Surface& surface, std::span<const Vec2<std::type_identity_t<S>>> uv,
                   std::span<Neighborhood<S>> out) {
  detail::check_room("neighborhoods", uv.size(), out.size());
  constexpr int n = block_size<S>;
  S u[n], v[n];
  DerivativeBlock<S, n> d;
  for (std::size_t first = 0; first < uv.size(); first += n) {
    const int count = int(std::min<std::size_t>(n, uv.size() - first));
    for (int k = 0; k < n; ++k) {  // a short last block repeats its first point
      const Vec2<S>& p = uv[first + std::size_t(k < count ? k : 0)];
      u[k] = p(0);
      v[k] = p(1);
    }
    fill_derivatives(surface, u, v, d);
    neighborhoods_from_derivatives(d, u, v, count, out.data() + first);
  }
}

/// Derivatives handed over as six arrays of N rows each — a surface evaluated elsewhere (numpy,
/// a GPU, another library) — rather than by a surface type.
template <class S>
struct DerivativeArrays {
  std::span<const Vec3<S>> position, dpdu, dpdv, d2pdu2, d2pdudv, d2pdv2;
};

/// The neighbourhood of every row k of `d` into out[k], at uv[k] (or (0, 0) when uv is empty):
/// the batched kernel, block_size<S> rows at a time, equal to neighborhood_from_derivatives()
/// of each row (status for status, value for value to rounding). std::length_error when the
/// arrays' lengths differ or out is shorter.
template <class S>
void neighborhoods_from_derivatives(const DerivativeArrays<std::type_identity_t<S>>& d,
                                    std::span<const Vec2<std::type_identity_t<S>>> uv,
                                    std::span<Neighborhood<S>> out) {
  const std::size_t count_all = d.position.size();
  for (const auto* a : {&d.dpdu, &d.dpdv, &d.d2pdu2, &d.d2pdudv, &d.d2pdv2})
    if (a->size() != count_all)
      throw std::length_error("neighborhoods_from_derivatives: " + std::to_string(count_all) +
                              " positions but " + std::to_string(a->size()) + " of a derivative");
  if (!uv.empty() && uv.size() != count_all)
    throw std::length_error("neighborhoods_from_derivatives: " + std::to_string(count_all) +
                            " positions but " + std::to_string(uv.size()) + " (u, v)");
  detail::check_room("neighborhoods_from_derivatives", count_all, out.size());
  constexpr int n = block_size<S>;
  S u[n], v[n];
  DerivativeBlock<S, n> block;
  for (std::size_t first = 0; first < count_all; first += n) {
    const int count = int(std::min<std::size_t>(n, count_all - first));
    for (int k = 0; k < n; ++k) {  // a short last block repeats its first row
      const std::size_t r = first + std::size_t(k < count ? k : 0);
      for (int c = 0; c < 3; ++c) {
        block.position[c][k] = d.position[r](c);
        block.dpdu[c][k] = d.dpdu[r](c);
        block.dpdv[c][k] = d.dpdv[r](c);
        block.d2pdu2[c][k] = d.d2pdu2[r](c);
        block.d2pdudv[c][k] = d.d2pdudv[r](c);
        block.d2pdv2[c][k] = d.d2pdv2[r](c);
      }
      u[k] = uv.empty() ? S(0) : uv[r](0);
      v[k] = uv.empty() ? S(0) : uv[r](1);
    }
    neighborhoods_from_derivatives(block, u, v, count, out.data() + first);
  }
}

/// The same neighbourhood with the opposite normal: n, D, H and every κ change sign, the
/// principal curvatures swap order (κ1' = −κ2) and with them their directions; K is unchanged.
template <class S>
Neighborhood<S> flip_orientation(const Neighborhood<S>& nb);

/// Normal curvature k_n = u̇ D u̇ᵀ / u̇ G u̇ᵀ along the parameter direction u̇ = [u̇ v̇] (§1.7).
template <class S>
S normal_curvature(const Neighborhood<S>& nb, Vec2<S> udot) {
  return (udot * nb.curvature * udot.transpose())(0) / (udot * nb.metric * udot.transpose())(0);
}

/// The 2-D parameter direction u̇ with u̇ T = direction3d for a tangent 3-D direction:
/// u̇ = direction3d Tᵀ G⁻¹ (§12's u″).
template <class S>
Vec2<S> parameter_direction(const Neighborhood<S>& nb, const Vec3<S>& direction3d);

/// Weingarten: ∂n/∂(u,v) = −D G⁻¹ T (2×3, §1.7 completed).
template <class S>
Mat23<S> normal_derivatives(const Neighborhood<S>& nb);

/// G⁻¹ = adj(G)/|x_u × x_v|² of a valid neighbourhood (zero for an invalid one): the one
/// inverse of the metric that every formula below and the wavefront's W use.
template <class S>
Mat2<S> inverse_metric(const Neighborhood<S>& nb);

/// W = ∂n/∂x on the tangent plane, dn = dx·W for tangent dx (3×3, symmetric there):
/// W = −Tᵀ G⁻¹ D G⁻¹ T (Weingarten; what a specular interface needs, §12). Zero if invalid.
template <class S>
Mat3<S> normal_gradient(const Neighborhood<S>& nb);

/// The neighbourhood of a surface known by its tangents T = [x_u; x_v] and a unit normal field
/// with derivatives ∂n/∂(u,v) (rows ∂n/∂u, ∂n/∂v) rather than by second derivatives: a mesh
/// triangle with interpolated vertex normals (§2, §3), where D = −sym(T ∂n/∂(u,v)ᵀ)
/// (D_ij = −x_i·n_j). The normal is x_u × x_v normalised, turned to the side of `side` (the
/// field's normal; `flipped` is then true); K, H, κ and the principal directions as for any
/// neighbourhood. Hessian rows are zero (unknown). Invalid as neighborhood_from_derivatives()
/// is.
template <class S>
Neighborhood<S> neighborhood_from_normal_field(const Vec3<S>& position, Vec2<S> uv,
                                               const Mat23<S>& tangents, const Mat23<S>& dn_duv,
                                               const Vec3<S>& side);

}  // namespace dgtex
