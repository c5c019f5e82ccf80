// Per-pixel footprints for a whole image, fast: the camera's ray family precomputed once per
// image, then the §6 → §8 → §1.10 chain for block_size<S> pixels at a time.
//
// For every pixel (i, j) whose ray hits the surface at (u, v): the ray wavefront's spread
// X = ∂x/∂(i,j) at the hit (§6), slid along the ray onto the tangent plane (§8,
// X_h = X − (X nᵀ)/(d·n) d), the texture Jacobian J = ∂(u,v)/∂(i,j) = X_h Tᵀ G⁻¹ and the
// footprint ellipse (§1.10). It is the chain of camera_ray_differentials(), transfer(),
// slide_onto_surface(), jacobian_from_surface_differentials() and Footprint::ellipse() —
// reference_pixel_footprint() below is exactly that, one pixel at a time, and the reference the
// batched and one-pixel calls are tested against — rearranged so that it needs no square root
// before the ellipse:
//   - the camera's rays form an affine family, x = o(i,j) + s·d(i,j) with o and d affine in
//     (i, j) (pinhole: o = the eye, d = c_xyz − c_w e; parallel: o = c_xyz/c_w, d = b_2), so
//     ∂d/∂(i,j) is a constant of the image;
//   - the slide and J are invariant to the scale of d and n, so the unnormalised d and
//     N = x_u × x_v serve, and J's rows come from the dual basis (x_v × N, N × x_u)/|N|².
// The results agree with the reference to rounding (tested, float and double) and, like it,
// with central differences of ray-cast (u, v). A pixel the fast path cannot vouch for (behind
// the eye, grazing, degenerate tangents, anything not finite) is recomputed by the reference,
// so its status is the reference's.
#pragma once

#include <algorithm>
#include <span>
#include <type_traits>

#include "dgtex/camera/ray.hpp"
#include "dgtex/footprint/footprint.hpp"
#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/geometry/surface_derivatives.hpp"

namespace dgtex {

/// A camera's rays, prepared once per image (§5, §6): the ray through (i, j) is
/// o(i,j) + s·d(i,j) with
///   pinhole (b23 ≠ 0; RayCase perspective and reverse_infinite alike):
///     o = e, d = i·d_i + j·d_j + d_0,
///   parallel (b23 = 0): o = c_xyz/c_w, d = b_2 (constant),
/// and in front of the eye where w_s = [x 1]·A_{:,3} > 0.
template <class S>
struct CameraRays {
  Camera<S> camera;                        ///< the camera itself, for the reference chain
  RayCase ray_case = RayCase::none;        ///< perspective, parallel, or none (status says why)
  Vec3<S> eye = Vec3<S>::Zero();           ///< pinhole: e = b_2/b23
  Mat23<S> ddirection = Mat23<S>::Zero();  ///< pinhole: rows d_i, d_j = b_r,xyz − b_r3 e
  Vec3<S> direction0 = Vec3<S>::Zero();    ///< pinhole: d_0 = b_3,xyz − b33 e; parallel: b_2
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

/// Prepares `camera`'s ray family; invalid when the camera is, or when its rays are at
/// infinity (RayCase none).
template <class S>
CameraRays<S> camera_rays(const Camera<S>& camera);

/// A pixel (or any screen point) and the (u, v) where its ray meets the surface.
template <class S>
struct PixelHit {
  Vec2<S> ij = Vec2<S>::Zero();
  Vec2<S> uv = Vec2<S>::Zero();
};

/// J and the ellipse of one pixel. Invalid pixels: `footprint.status` says why, and the
/// ellipse is the zero-size default (never NaN).
template <class S>
struct PixelFootprint {
  Footprint<S> footprint;
  Ellipse<S> ellipse;
  bool valid() const { return footprint.valid(); }
};

/// The reference: one pixel through the general chain (camera_ray_differentials(), transfer()
/// to the hit, slide_onto_surface(), jacobian_from_surface_differentials(), ellipse()) with
/// the first-order derivatives `d` of the surface at the hit. behind_eye / at_infinity when
/// the hit is not in front of the eye, edge_on when the ray grazes the tangent plane.
template <class S>
PixelFootprint<S> reference_pixel_footprint(const CameraRays<S>& rays,
                                            const SurfaceDerivatives<S>& d, Vec2<S> ij);

/// One pixel through the batched arithmetic (the block kernel with a single lane): equal to
/// what pixel_footprints() gives that pixel, and several times cheaper than the reference
/// chain (bench/RESULTS.md); a pixel the fast path cannot vouch for goes to the reference, so
/// statuses are the reference's.
template <class S>
PixelFootprint<S> pixel_footprint(const CameraRays<S>& rays, const SurfaceDerivatives<S>& d,
                                  Vec2<S> ij);

/// The footprints of N = block_size<S> pixels (ij[k], hit derivatives in lane k of `d`) into
/// out[0, count).
template <class S>
void pixel_footprints_from_derivatives(const CameraRays<S>& rays,
                                       const DerivativeBlock<S, block_size<S>>& d,
                                       const S (&i)[block_size<S>], const S (&j)[block_size<S>],
                                       int count, PixelFootprint<S>* out);

namespace detail {
/// Whether pixel_footprints_from_derivatives() writes a full block out by transposed tiles at
/// the current SIMD level (as detail::tiled_write_out() for neighbourhoods). For tests and
/// benchmarks.
template <class S>
bool tiled_footprint_write_out();

/// Calls f(derivatives, i, j, u, v, first, count) for each block of block_size<S> hits, the
/// surface's derivatives through fill_derivatives(); a short last block repeats its first hit.
template <class Surface, class S, class F>
void for_each_hit_block(const Surface& surface, std::span<const PixelHit<S>> hits, F&& f) {
  constexpr int n = block_size<S>;
  S u[n], v[n], i[n], j[n];
  DerivativeBlock<S, n> d;
  for (std::size_t first = 0; first < hits.size(); first += n) {
    const int count = int(std::min<std::size_t>(n, hits.size() - first));
    for (int k = 0; k < n; ++k) {
      const PixelHit<S>& h = hits[first + std::size_t(k < count ? k : 0)];
      i[k] = h.ij(0), j[k] = h.ij(1), u[k] = h.uv(0), v[k] = h.uv(1);
    }
    fill_derivatives(surface, u, v, d);
    f(d, i, j, u, v, first, count);
  }
}
}  // namespace detail

/// The footprint of every hit into out[k] (std::length_error if out is shorter than hits; S is
/// deduced from `out`), block_size<S> pixels at a time, the surface's derivatives through
/// fill_derivatives().
template <class Surface, class S>
void pixel_footprints(const CameraRays<S>& rays, const Surface& surface,
                      std::span<const PixelHit<std::type_identity_t<S>>> hits,
                      std::span<PixelFootprint<S>> out) {
  detail::check_room("pixel_footprints", hits.size(), out.size());
  detail::for_each_hit_block(surface, hits,
                             [&](const auto& d, const auto& i, const auto& j, const auto&,
                                 const auto&, std::size_t first, int count) {
                               pixel_footprints_from_derivatives(rays, d, i, j, count,
                                                                 out.data() + first);
                             });
}

/// The same, and the whole neighbourhood at every hit into nb[k] (what shading needs besides
/// the footprint: curvature, principal directions), from one evaluation of the surface's
/// derivatives per block: equal to neighborhoods() of the hits' (u, v) and to the
/// footprint-only call (tested), and cheaper than the two (bench/RESULTS.md).
template <class Surface, class S>
void pixel_footprints(const CameraRays<S>& rays, const Surface& surface,
                      std::span<const PixelHit<std::type_identity_t<S>>> hits,
                      std::span<PixelFootprint<S>> out, std::span<Neighborhood<S>> nb) {
  detail::check_room("pixel_footprints", hits.size(), out.size());
  detail::check_room("pixel_footprints (neighbourhoods)", hits.size(), nb.size());
  detail::for_each_hit_block(surface, hits,
                             [&](const auto& d, const auto& i, const auto& j, const auto& u,
                                 const auto& v, std::size_t first, int count) {
                               neighborhoods_from_derivatives(d, u, v, count, nb.data() + first);
                               pixel_footprints_from_derivatives(rays, d, i, j, count,
                                                                 out.data() + first);
                             });
}

}  // namespace dgtex
