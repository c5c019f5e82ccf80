// Wavefront tracing with the 2×2 curvature tensor (seed §12, formulas.md §12 corrected): the
// state is a point, a unit direction d, a right-handed frame (e1, e2) ⊥ d (e1 × e2 = d) and Q
// in that frame, with κ = −dn·dx/dx·dx (κ = −1/d for a pinhole, 0 for a plane wave).
//   transfer     Q′ = Q (I − dQ)⁻¹ (directions do not rotate); focus when I − dQ is singular
//   reflection   C_r Q_r C_r = C_i Q_i C_i + 2 cos θ_i D′,   C_i = diag(1, cos θ_i), C_r = diag(1,
//   −cos θ_i) refraction   C_t Q_t C_t = μ C_i Q_i C_i + γ D′,         C_t = diag(1, cos θ_t)
// in the common frame u′ = d × n_s/|d × n_s| (any u′ ⊥ d at normal incidence), with the incident
// Q rotated into (u′, d × u′) by Q′ = R Q Rᵀ (formulas.md: the seed's Euler formula has an
// ambiguous sign), D′ = −E W Eᵀ, E = [u′; u′ × n_s], and outgoing frame (u′, d_out × u′).
// Principal curvatures and axes use the robust symmetric 2×2 form (no 0/0 at Q_uv = 0).
#pragma once

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/wavefront/interface.hpp"

namespace dgtex {

template <class S>
struct Wavefront {
  Vec3<S> position = Vec3<S>::Zero();
  Vec3<S> direction = Vec3<S>::Zero();  ///< unit
  Vec3<S> e1 = Vec3<S>::Zero();         ///< frame ⊥ direction, e1 × e2 = direction
  Vec3<S> e2 = Vec3<S>::Zero();
  Mat2<S> q = Mat2<S>::Zero();  ///< curvature tensor in (e1, e2)
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }
};

/// Q = −X₂⁻¹D₂ of ray differentials, in a frame ⊥ d (see camera/wavefront.hpp).
template <class S>
Wavefront<S> wavefront_from_differentials(const RayDifferentials<S>& r);

/// Free-space transfer by `distance`; Status::focus at (or numerically at) a focus.
template <class S>
Wavefront<S> transfer(const Wavefront<S>& w, S distance);

/// Reflection at `s` (w.position must be the hit point).
template <class S>
Wavefront<S> reflect(const Wavefront<S>& w, const Interface<S>& s);

/// Refraction from eta_i into eta_t; total_internal_reflection when impossible.
template <class S>
Wavefront<S> refract(const Wavefront<S>& w, const Interface<S>& s, S eta_i, S eta_t);

/// A ray bundle's specular event by §12's curvature-tensor law instead of Igehy's differential
/// one (ray_differential_tracing.hpp's reflect/refract): the bundle r at the hit (advanced to
/// it) gives its wavefront Q = −X₂⁻¹D₂, Q is reflected or refracted as above, and the outgoing
/// differentials are the position differentials slid onto the surface, X_h, with directions
/// D = −(X_h Fᵀ) Q′ F (F: the outgoing frame's rows e1, e2). The same first-order wavefront
/// as Igehy's, computed a second way (the renderer's `--footprint wavefront`). The ray itself
/// is the exact reflected or refracted one.
template <class S>
RayDifferentials<S> reflect_by_wavefront(const RayDifferentials<S>& r, const Interface<S>& s);
template <class S>
RayDifferentials<S> refract_by_wavefront(const RayDifferentials<S>& r, const Interface<S>& s,
                                         S eta_i, S eta_t);

/// The principal curvatures κ1 ≥ κ2 and unit 3-D axes of a wavefront.
template <class S>
struct WavefrontAxes {
  S kappa1, kappa2;
  Vec3<S> axis1, axis2;
};
template <class S>
WavefrontAxes<S> principal_axes(const Wavefront<S>& w);

/// The footprint-area ratio after transferring by `distance`: det(I − dQ) = K(0)/K(d)
/// (formulas.md §12.1: the "pixel size varies inversely with curvature" claim only holds for
/// umbilic wavefronts).
template <class S>
S area_ratio(const Wavefront<S>& w, S distance) {
  return (Mat2<S>::Identity() - distance * w.q).determinant();
}

}  // namespace dgtex
