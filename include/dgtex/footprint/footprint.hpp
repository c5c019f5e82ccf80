// The pixel's footprint in texture space, derived from J = ∂(u,v)/∂(i,j) (seed §1.10–1.16).
//
// SIZE CONVENTION (stated once, here): the pixel is the unit square (conventions.hpp §8), and
// every size is a full width — a diameter — of the image of that pixel:
//   parallelogram  the image of the unit square: corner offsets Q·J, Q = ±½ (§1.10)
//   rectangle      its bounding box: Δu = |u_i| + |u_j|, Δv = |v_i| + |v_j| (§1.11)
//   ellipse        the image of the pixel's inscribed disc (diameter 1): major and minor
//                  diameters σ₁, σ₂ (J's singular values) along unit texture-space axes
//   circle         diameter ‖J‖ under a chosen norm (§1.12, §13): σ₁ contains the ellipse,
//                  Heckbert ∈ [σ₁/√2, σ₁], √|det J| has the ellipse's area
// A footprint made from an invalid Jacobian has status no_derivatives (or the Jacobian's
// reason) and no shape: filters must treat that explicitly, never as a zero-size footprint.
#pragma once

#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/math/norms.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

namespace detail {
/// §1.10 in plain scalars — the one ellipse kernel, inlined into the batched footprint's lanes
/// and called by Footprint::ellipse(): for J = [[u_i, v_i], [u_j, v_j]], the eigen-decomposition
/// of JᵀJ gives the axes; σ₁ = √λ₁ (no cancellation: λ₁ = mean + r of a positive semi-definite
/// matrix) and σ₂ = |det J|/σ₁ (as accurate absolutely, ε σ₁, as a difference of roots, and
/// one square root fewer); σ₂ = 0 when σ₁ = 0. (v0, v1) is the unit major axis.
template <class S>
struct EllipseScalars {
  S major, minor, v0, v1;
};
template <class S>
[[gnu::always_inline]] inline EllipseScalars<S> ellipse_scalars(S ui, S vi, S uj, S vj) {
  const Eigen2Scalars<S> eig =
      symmetric_eigen2_scalars(ui * ui + uj * uj, ui * vi + uj * vj, vi * vi + vj * vj);
  const S s1 = std::sqrt(eig.lambda1);
  const S s2 = s1 > S(0) ? std::abs(ui * vj - vi * uj) / s1 : S(0);
  return {s1, s2, eig.v0, eig.v1};
}
}  // namespace detail

template <class S>
struct Ellipse {
  S major_diameter = S(0);             ///< σ₁
  S minor_diameter = S(0);             ///< σ₂
  Vec2<S> major_axis = Vec2<S>(1, 0);  ///< unit, texture space
  Vec2<S> minor_axis = Vec2<S>(0, 1);  ///< unit, ⊥ major_axis
};

template <class S>
struct Footprint {
  Mat2<S> duv_dij = Mat2<S>::Zero();
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }

  /// Corner offsets from the centre texel, in cyclic order (4×2; rows (du, dv)) (§1.10).
  Eigen::Matrix<S, 4, 2> parallelogram() const;
  /// Full width and height of the parallelogram's bounding box (Δu, Δv) (§1.11).
  Vec2<S> rectangle() const;
  /// The image of the inscribed disc (§1.10).
  Ellipse<S> ellipse() const;
  /// The diameter of the isotropic footprint under `norm` (§1.12, §13).
  S circle_diameter(Norm norm) const { return dgtex::norm(duv_dij, norm); }
  /// J as a texture lookup takes it (Texture::sample), status kept.
  TextureJacobian<S> jacobian() const { return {duv_dij, status}; }
};

template <class S>
Footprint<S> make_footprint(const TextureJacobian<S>& j);

/// The footprint of a solid-texture lookup (§1.15–1.16): the image of the pixel in (u,v,w) is a
/// flat ellipse in 3-D, with diameters σ₁, σ₂ of the 2×3 Jacobian along unit 3-D axes; its
/// enclosing "sphere" has diameter ‖J‖ under a norm.
template <class S>
struct SolidFootprint {
  Mat23<S> duvw_dij = Mat23<S>::Zero();
  Status status = Status::no_derivatives;
  bool valid() const { return status == Status::ok; }

  S major_diameter() const { return singular_values(duvw_dij).sigma1; }
  S minor_diameter() const { return singular_values(duvw_dij).sigma2; }
  /// The unit 3-D texture-space axis of the major diameter.
  Vec3<S> major_axis() const;
  S sphere_diameter(Norm norm) const { return dgtex::norm(duvw_dij, norm); }
};

template <class S>
SolidFootprint<S> make_solid_footprint(const SolidTextureJacobian<S>& j);

}  // namespace dgtex
