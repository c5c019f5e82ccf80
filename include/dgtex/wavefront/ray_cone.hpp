// Ray cones (Akenine-Möller et al., "Texture Level of Detail Strategies for Real-Time Ray
// Tracing", Ray Tracing Gems 2019; "Improved Shader and Texture Level of Detail Using Ray
// Cones", JCGT 2021): a pixel's footprint carried as one width and one spread angle instead of
// §12's 2×3 differentials — the cheap models the footprint study (docs/footprint-accuracy.md)
// measures the wavefront against.
//
// Both numbers are *full* quantities: `width` is the cone's whole diameter, `spread` its whole
// opening angle, so that straight from a pinhole the width a distance t away is one pixel's
// width, spread·t, as the camera's differentials give. (Taking the half-angle — the trap the
// JCGT paper's errata describe — halves every footprint.) Rays across the cone are modelled
// paraxially: at transverse offset y (|y| ≤ width/2) the ray's angle to the axis is
// y·spread/width, so a converging cone (spread < 0) passes a focus where width changes sign.
//   transfer    width += spread·t
//   reflection  spread += 2 H⁺ width
//   refraction  width ← width √(cos θ_t / cos θ_i)
//               spread ← μ √(cos θ_i / cos θ_t) spread + (μ cos θ_i − cos θ_t) H⁺ width / √(cos θ_i
//               cos θ_t)
// where H⁺ = (tr W − n W nᵀ)/2 is the mean normal curvature of the interface as the ray sees it
// (W of the facing normal: > 0 where the surface bulges towards the ray) and μ = η_i/η_t. An
// isotropic cone cannot follow the two principal directions of an astigmatic surface, nor the
// foreshortening within the plane of incidence: the factors above are the geometric means of
// the in-plane and out-of-plane laws, exact at normal incidence on umbilic surfaces. The papers
// estimate the curvature from G-buffer or triangle normals; here it is the surface's exact W.
#pragma once

#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/wavefront/interface.hpp"

namespace dgtex {

template <class S>
struct RayCone {
  S width = S(0);   ///< full diameter where the ray now starts (world units; < 0 past a focus)
  S spread = S(0);  ///< full opening angle (radians; < 0 converging)
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

/// The camera's cone: the pixel at the image centre — its spread (perspective) or width
/// (orthographic), the geometric mean over i and j; the same for every pixel, as in the
/// papers. Invalid where the centre ray is.
template <class S>
RayCone<S> camera_ray_cone(const Camera<S>& camera);

/// The cone a distance t along its ray. non_finite_input for a non-finite t.
template <class S>
RayCone<S> transfer(const RayCone<S>& c, S t);

/// Reflection of a cone travelling along unit `direction` at `s` (its normal facing the ray).
template <class S>
RayCone<S> reflect(const RayCone<S>& c, const Interface<S>& s, const Vec3<S>& direction);

/// Refraction from eta_i into eta_t: total_internal_reflection when impossible, edge_on when
/// grazing, invalid_parameter for an index that is not positive and finite.
template <class S>
RayCone<S> refract(const RayCone<S>& c, const Interface<S>& s, const Vec3<S>& direction, S eta_i,
                   S eta_t);

/// The cone's footprint at the point x of its ray (direction d) as ray differentials for the
/// §8 slide (footprint/ray_jacobian.hpp): X = |width|·[e1; e2] for an orthonormal e1, e2 ⊥ d
/// (a circle, so which pair does not matter), Dd = spread·[e1; e2]. Sliding it onto the surface
/// gives the anisotropic cone's ellipse (JCGT 2021).
template <class S>
RayDifferentials<S> cone_differentials(const RayCone<S>& c, const Vec3<S>& x, const Vec3<S>& d);

/// The isotropic cone's J (Ray Tracing Gems 2019): a circle in (u,v) whose diameter is the
/// cone's width over |n·d| — the major axis of the cone's ellipse on the surface — times the
/// surface's (u,v) scale √(texture area / world area). From the anisotropic cone's J (whose
/// |det| is width²/|n·d| times that area ratio): ρ·I with ρ = √(|det J| / |n·d|).
template <class S>
TextureJacobian<S> isotropic_cone_jacobian(const TextureJacobian<S>& cone_jacobian,
                                           const Vec3<S>& direction, const Vec3<S>& normal);

}  // namespace dgtex
