// Ray differentials through specular interfaces (Igehy 1999, in formulas.md §12's row form with
// unit directions): the state is the ray (origin, d) and X = ∂x/∂(i,j), Dd = ∂d/∂(i,j) (2×3).
//   transfer      X ← X + t Dd
//   at a surface  X_h = X − (X n_sᵀ)/(d·n_s) d  (the §8 slide), Dn = X_h W
//   reflection    Dd_r = Dd − 2[(d·n_s) Dn + ∂(d·n) n_s],  ∂(d·n) = Dd n_sᵀ + Dn dᵀ
//   refraction    Dd_t = μ Dd + γ Dn + ∂γ n_s,  ∂γ = −(μ + μ²(d·n_s)/cos θ_t) ∂(d·n)
// This carries the footprint as well as the curvature; the curvature-tensor form
// (wavefront_tracing.hpp) is the second, independent implementation, and they agree.
#pragma once

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/wavefront/interface.hpp"

namespace dgtex {

/// The ray moved a distance t along itself: origin + t d, X + t Dd. non_finite_input for a
/// non-finite t; a valid ray whose result overflows is non_finite_result; a ray without
/// differentials (invalid) still moves, its status kept.
template <class S>
RayDifferentials<S> advance(const RayDifferentials<S>& r, S t);

/// Reflection at `s` (r.origin must be the hit point s.position, e.g. after advance()).
/// edge_on for a grazing ray.
template <class S>
RayDifferentials<S> reflect(const RayDifferentials<S>& r, const Interface<S>& s);

/// Refraction from index eta_i into eta_t at `s`; total_internal_reflection when impossible;
/// invalid_parameter for an index that is not a positive finite number.
template <class S>
RayDifferentials<S> refract(const RayDifferentials<S>& r, const Interface<S>& s, S eta_i, S eta_t);

}  // namespace dgtex
