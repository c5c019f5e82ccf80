// Specular anti-aliasing from the footprint: the spread of the shading normal over a pixel,
// from the surface's shape operator W = ∂n/∂x (geometry/neighborhood.hpp) times the pixel's
// footprint on the surface ∂x/∂(i,j) (footprint/ray_jacobian.hpp, after any mirrors and glass:
// §12), turned into extra GGX roughness (Kaplanyan et al. 2016; Tokuyoshi & Kaplanyan 2019 take
// ∂n/∂(i,j) from screen-space derivatives of the normal instead).
//
// Over the pixel the normal moves by dn = [di dj] · ∂n/∂(i,j); under a pixel filter whose
// variance is σ_p² along each screen axis (a box pixel's is 1/12), the normal's tangential
// components have covariance Σ = σ_p² Nᵀ N, N = ∂n/∂(i,j) · Fᵀ in the shading frame F (rows:
// tangent, bitangent). A microfacet slope distribution of roughness α has slope covariance
// diag(α_x², α_y²)/2 (Beckmann's; used for GGX as Kaplanyan et al. do), so the widened lobe's
// slope covariance is that plus Σ: its eigenvectors are the new frame (rotated in the tangent
// plane: the widening is anisotropic), 2 × its eigenvalues the new α².
//
// Normal maps add their own spread, from moments (LEAN mapping's idea, Olano & Baker 2010, on
// the normal's tangential components t = (n_x, n_y) rather than on slopes — the same to first
// order in the tilt): a companion texture of E[t_x²], E[t_y²], E[t_x t_y] filtered over the
// same footprint as the map, whose filtered value gives E[t]; the covariance E[t tᵀ] − E[t]E[t]ᵀ
// is the spread of the map's normals under the footprint, anisotropic (ribs spread across
// themselves, not along).
#pragma once

#include "dgtex/shading/ggx.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex {

/// Σ = pixel_variance · Nᵀ N with N = dn_dij · frameᵀ (2×2, in the frame's axes).
/// `dn_dij`: ∂n/∂(i,j), rows ∂n/∂i, ∂n/∂j; `frame`: rows tangent, bitangent (orthonormal).
template <class S>
Mat2<S> normal_covariance(const Mat23<S>& dn_dij, const Mat23<S>& frame, S pixel_variance);

template <class S>
struct WidenedRoughness {
  GgxRoughness<S> alpha;  ///< along the new frame's rows
  Mat23<S> frame;         ///< rows tangent, bitangent: the input frame turned in its plane
};

/// GGX roughness `alpha` in `frame` widened by the normal's covariance Σ (in that frame's
/// axes); each new α is at most `max_alpha`. Σ = 0 returns the input unchanged.
template <class S>
WidenedRoughness<S> widen_roughness(const GgxRoughness<S>& alpha, const Mat23<S>& frame,
                                    const Mat2<S>& covariance, S max_alpha = S(1));

/// The second-moment image of a tangent-space normal map (rgb = (t + 1)/2): three channels
/// t_x², t_y², t_x t_y per texel (at most 4 channels in; the first three are the normal).
Image normal_map_moments(const Image& normal_map);

/// The covariance of the map's tangential normal components under a footprint, from the map's
/// filtered first moments t̄ = (t̄_x, t̄_y) and its moment image's filtered (E[t_x²], E[t_y²],
/// E[t_x t_y]), clamped to be positive semi-definite (filtering rounds).
Mat2<double> normal_map_covariance(const Vec2<double>& mean, const Vec3<double>& second);

}  // namespace dgtex
