// The glossy material's BRDF: a GGX specular layer over a Lambertian base, metallic or
// dielectric, as glTF 2.0's metallic–roughness model defines it (its Appendix B):
//   dielectric = (1 − F_d) · base/π + F_d · spec,   F_d = Schlick(0.04, wo·h)
//   metal      = F_m · spec,                        F_m = Schlick(base, wo·h), per channel
//   f          = (1 − metallic) · dielectric + metallic · metal
// with spec = D G2 / (4 |n·wo| |n·wi|) (ggx.hpp). Single scattering: the energy the GGX layer
// loses to multiple bounces (docs/shading.md tabulates it; tests/shading checks it) is not
// restored.
//
// Vectors are in the local shading frame of ggx.hpp (z = the shading normal). Colours are
// linear RGB.
#pragma once

#include "dgtex/shading/ggx.hpp"

namespace dgtex {

/// A cosine-distributed direction about +z from two uniform numbers in [0, 1) (Malley's
/// method): density cos θ/π. The base layer's sampling, and any Lambertian surface's.
Vec3<double> cosine_direction(double u1, double u2);

struct GlossyBrdf {
  Vec3<double> base_color = Vec3<double>(0.8, 0.8, 0.8);
  double metallic = 0;                   ///< [0, 1]
  GgxRoughness<double> alpha{0.1, 0.1};  ///< α = roughness² per frame axis, in (0, 1]
  /// Multiplies the specular layer (1: as defined). Specular anti-aliasing sets it to
  /// E(μ, α₀)/E(μ, α) so that a widened lobe keeps the albedo of the original (ggx_albedo).
  double specular_scale = 1;

  /// f(wo, wi) · cos θ_i (zero unless both are above the surface).
  Vec3<double> eval_cos(const Vec3<double>& wo, const Vec3<double>& wi) const;
  /// The density (per unit solid angle) with which sample() draws wi.
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const;

  struct Sample {
    Vec3<double> wi = Vec3<double>::Zero();
    Vec3<double> weight = Vec3<double>::Zero();  ///< eval_cos / pdf
    double pdf = 0;                              ///< 0: no sample (wo below, or wi below)
  };
  /// wi by one of the two lobes — the specular by its visible normals, the base by cos θ —
  /// chosen by u(0) with probability specular_probability(); u(1), u(2) draw within the lobe.
  Sample sample(const Vec3<double>& wo, const Vec3<double>& u) const;

  /// How often sample() takes the specular lobe: its share of the reflectance at normal
  /// incidence (1 for a metal, never below 0.1 where there is a base).
  double specular_probability() const;
  /// The specular layer's normal-incidence Fresnel: mix(0.04, base, metallic) per channel.
  Vec3<double> f0() const;
  /// The material's reflectance under uniform light, approximated by its normal-incidence
  /// Fresnel: (1 − metallic)(1 − 0.04) base + mix(0.04, base, metallic) (the renderer's
  /// ambient term).
  Vec3<double> ambient_reflectance() const;
};

}  // namespace dgtex
