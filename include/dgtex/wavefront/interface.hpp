// A surface point as a specular interface sees it (seed §12): the hit position, the unit normal
// n_s facing the incoming ray, and the normal's derivative along the surface, dn = dx·W (3×3,
// for tangent dx). From a Neighborhood W = −Tᵀ G⁻¹ D G⁻¹ T (Weingarten); for the Monge frame of
// an implicit surface this equals §1.9's ∇n on tangent displacements. Both wavefront
// representations (ray differentials and the curvature tensor) read only this.
#pragma once

#include "dgtex/geometry/neighborhood.hpp"

namespace dgtex {

template <class S>
struct Interface {
  Vec3<S> position = Vec3<S>::Zero();
  Vec3<S> normal = Vec3<S>::Zero();  ///< unit
  Mat3<S> dndx = Mat3<S>::Zero();    ///< W: dn = dx·W for tangent dx (symmetric on the plane)
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }
};

/// The interface of a valid neighbourhood, oriented so that its normal faces a ray travelling
/// along `direction` (d·n < 0): if not, n and W are negated (formulas.md §12: D must be taken
/// w.r.t. the n_s that faces the ray). Status edge_on when d·n = 0.
template <class S>
Interface<S> facing_interface(const Neighborhood<S>& nb, const Vec3<S>& direction);

/// The same from a normal and its W given directly (a mesh's interpolated normal with the
/// triangle's W; the one orientation rule for both).
template <class S>
Interface<S> facing_interface(const Vec3<S>& position, const Vec3<S>& normal, const Mat3<S>& dndx,
                              const Vec3<S>& direction);

/// Reflected direction n_r = d − 2(d·n)n (§12).
template <class S>
Vec3<S> reflect_direction(const Vec3<S>& d, const Vec3<S>& n) {
  return d - S(2) * d.dot(n) * n;
}

/// Refraction by Snell's law in the seed's form n_t = μ n_i + γ n_s (μ = η_i/η_t,
/// γ = μ cos θ_i − cos θ_t, cos θ_i = −d·n_s > 0). `valid` false on total internal reflection.
template <class S>
struct Refraction {
  Vec3<S> direction = Vec3<S>::Zero();
  S mu = S(1), cos_i = S(0), cos_t = S(0), gamma = S(0);
  bool valid = false;
};
template <class S>
Refraction<S> refract_direction(const Vec3<S>& d, const Vec3<S>& n, S eta_i, S eta_t);

}  // namespace dgtex
