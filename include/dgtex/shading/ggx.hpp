// GGX (Trowbridge–Reitz) microfacet reflection, anisotropic: the distribution of normals, Smith
// masking (height-correlated for masking–shadowing), Schlick's Fresnel and the sampling of
// visible normals (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
//
// Every vector is in the local shading frame: z along the (shading) normal, x along the frame's
// tangent, y along its bitangent; α_x, α_y are the roughness along x and y (α = 0: a mirror;
// α = 1: the roughest, near-uniform distribution). Vectors below the surface (z ≤ 0) get zero
// distribution, masking and density, never NaN.
#pragma once

#include "dgtex/math/conventions.hpp"

namespace dgtex {

/// GGX roughness along the frame's tangent (x) and bitangent (y).
template <class S>
struct GgxRoughness {
  S x = S(0.5);
  S y = S(0.5);
};

/// D(h): the density of microfacet normals h (unit) per unit solid angle, with ∫ D(h) h_z dω_h = 1.
template <class S>
S ggx_distribution(const Vec3<S>& h, const GgxRoughness<S>& a);

/// Smith's Λ(w) for GGX: the masking function is G1 = 1/(1 + Λ).
template <class S>
S ggx_lambda(const Vec3<S>& w, const GgxRoughness<S>& a);

/// G1(w): the fraction of the microsurface seen from w (unit, z > 0) that is visible.
template <class S>
S ggx_masking(const Vec3<S>& w, const GgxRoughness<S>& a);

/// G2(wo, wi) = 1/(1 + Λ(wo) + Λ(wi)): height-correlated masking–shadowing.
template <class S>
S ggx_masking_shadowing(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a);

/// The specular microfacet BRDF times cos θ_i with a Fresnel factor of 1:
/// D(h) G2(wo, wi) / (4 wo_z), h = (wo + wi)/|wo + wi|. (Multiply by F(wo·h).)
template <class S>
S ggx_reflection_cos(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a);

/// A normal of the distribution of normals visible from wo (z > 0), from two uniform numbers
/// in [0, 1): its density is ggx_visible_normal_pdf.
template <class S>
Vec3<S> ggx_sample_visible_normal(const Vec3<S>& wo, const GgxRoughness<S>& a, const Vec2<S>& u);

/// D_wo(h) = G1(wo) max(0, wo·h) D(h) / wo_z, per unit solid angle of h.
template <class S>
S ggx_visible_normal_pdf(const Vec3<S>& wo, const Vec3<S>& h, const GgxRoughness<S>& a);

/// The density of wi = reflect(wo, h) with h drawn by ggx_sample_visible_normal:
/// D_wo(h) / (4 wo·h), per unit solid angle of wi.
template <class S>
S ggx_reflection_pdf(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a);

/// E(μ, α): the single-scattering albedo ∫ D G2 / (4 μ) dω_i of an isotropic GGX layer with
/// F = 1, seen at cos θ_o = μ — what the white furnace returns (< 1: the energy multiple
/// scattering would return is lost). Interpolated (bilinearly in μ and √α) from a 17 × 17 table
/// that the first call tabulates (thread-safely) by quadrature over half-vectors; its accuracy
/// against a finer quadrature is tested in tests/shading.
double ggx_albedo(double mu, double alpha);

/// Schlick's Fresnel F = f0 + (1 − f0)(1 − cos θ)⁵ for cos θ = wo·h ∈ [0, 1].
template <class S>
S schlick_fresnel(S f0, S cos_theta) {
  const S m = S(1) - cos_theta, m2 = m * m;
  return f0 + (S(1) - f0) * (m2 * m2 * m);
}

}  // namespace dgtex
