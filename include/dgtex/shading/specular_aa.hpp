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
#pragma once

#include "dgtex/shading/ggx.hpp"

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

}  // namespace dgtex
