// The differential-geometric neighbourhood of a surface point (seed §1.1–1.9, §1.18).
//
// A Neighborhood holds every field of the seed's SurfaceNeighborhood struct that belongs to the
// surface itself, and what §3 and §12 need beyond it: mean curvature, principal curvatures and
// their directions, the normal's orientation, and a validity status. Screen-dependent fields
// (Jacobians, footprints) belong to the footprint module.
//
// Sign and orientation conventions: see dgtex/math/conventions.hpp (κ > 0 bends towards n).
#pragma once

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

}  // namespace dgtex
