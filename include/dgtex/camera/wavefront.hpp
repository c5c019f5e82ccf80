// The ray wavefront of the camera (seed §6): the family of rays x(i, j; t) through the pixels,
// carried as ray differentials so that later stages (the §8 slide onto a surface, §12's
// reflections) get the footprint and not only the curvature.
//
// For a ray from screen point (i, j): origin o (the near-plane point p0 when c_w ≠ 0, else the
// eye), unit direction d, and their screen derivatives X = ∂o/∂(i,j), Dd = ∂d/∂(i,j) (2×3,
// rows ∂/∂i and ∂/∂j). Transfer to distance t along the ray: X(t) = X + t Dd (Igehy).
// The curvature tensor of the wavefront, κ = −dn·dx/dx·dx in a frame ⊥ d, is
// Q = −X₂⁻¹ D₂ (X₂, D₂ the differentials in that frame); for a pinhole camera it is umbilic
// with κ = b23/|g| = −1/|p0 − e| (formulas.md §6: both printed versions are wrong off-axis),
// and 0 for an orthographic camera.
#pragma once

#include "dgtex/camera/ray.hpp"

namespace dgtex {

template <class S>
struct RayDifferentials {
  Vec3<S> origin = Vec3<S>::Zero();
  Vec3<S> direction = Vec3<S>::Zero();         ///< unit
  Mat23<S> dorigin_dij = Mat23<S>::Zero();     ///< X = ∂origin/∂(i,j)
  Mat23<S> ddirection_dij = Mat23<S>::Zero();  ///< Dd = ∂direction/∂(i,j)
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
  /// The same ray in another precision, status kept.
  template <class T>
  RayDifferentials<T> cast() const {
    return {origin.template cast<T>(), direction.template cast<T>(), dorigin_dij.template cast<T>(),
            ddirection_dij.template cast<T>(), status};
  }
};

/// The camera's ray and its differentials at screen point (i, j) (§6, all §5.1 cases).
template <class S>
RayDifferentials<S> camera_ray_differentials(const Camera<S>& camera, Vec2<S> ij);

/// X(t) = X + t Dd: the position differentials a distance t along the ray.
template <class S>
Mat23<S> transfer(const RayDifferentials<S>& r, S t) {
  return r.dorigin_dij + t * r.ddirection_dij;
}

/// The 2×2 wavefront curvature tensor Q = −X₂⁻¹D₂ at distance t along the ray, in the frame
/// e1 = the ⊥-d part of ∂x/∂i (normalised), e2 = d × e1. Status::singular where X₂ is (a
/// focus or the eye itself, where every ray meets).
template <class S>
struct WavefrontCurvature {
  Mat2<S> q = Mat2<S>::Zero();
  Vec3<S> e1 = Vec3<S>::Zero(), e2 = Vec3<S>::Zero();
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};
template <class S>
WavefrontCurvature<S> wavefront_curvature(const RayDifferentials<S>& r, S t = S(0));

/// The closed form of the camera wavefront's (umbilic) curvature at the near-plane point:
/// κ = b23/|g| with g = b_2 − b23 p0 (formulas.md §6, corrected). 0 for orthographic cameras;
/// nullopt when the near plane is at infinity (c_w = 0: the rays start at the eye, a focus).
template <class S>
std::optional<S> camera_wavefront_curvature(const Camera<S>& camera, Vec2<S> ij);

}  // namespace dgtex
