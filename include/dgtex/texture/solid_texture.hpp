// Solid (3-D) textures (seed §1.13–1.16): a 3-D parametrization [x y z] = [u v w 1]·P of space,
// and a procedural solid checkerboard whose exact box-filtered value over any axis-aligned box in
// (u, v, w) is known in closed form, filtered over the pixel's footprint from the 2×3 Jacobian
// ∂(u,v,w)/∂(i,j) (§8).
#pragma once

#include <Eigen/LU>

#include "dgtex/footprint/footprint.hpp"

namespace dgtex {

/// [x y z] = [u v w 1]·P with P 4×3: rows x_u, x_v, x_w (the 3-D tangents, §1.14) and the
/// origin x_o.
template <class S>
struct SolidParametrization {
  Eigen::Matrix<S, 4, 3> p =
      (Eigen::Matrix<S, 4, 3>() << Mat3<S>::Identity(), Vec3<S>::Zero()).finished();

  Vec3<S> position(const Vec3<S>& uvw) const { return uvw.homogeneous() * p; }
  /// ∂(x,y,z)/∂(u,v,w): the top 3×3.
  Mat3<S> dxyz_duvw() const { return p.template topRows<3>(); }
  /// [u v w] = ([x y z] − x_o)·(top 3×3)⁻¹ (§1.14's lookup).
  Vec3<S> uvw(const Vec3<S>& x) const { return (x - p.row(3)) * Mat3<S>(dxyz_duvw().inverse()); }
};

/// The solid checkerboard: 1 where ⌊u⌋ + ⌊v⌋ + ⌊w⌋ is odd, 0 where even.
template <class S>
S solid_checker(const Vec3<S>& uvw);

/// Its exact average over the box centre ± half_extents (any sizes ≥ 0): with the square wave
/// s(x) = ±1 (+1 on even cells) the checker is (1 − s(u)s(v)s(w))/2, and the product separates,
/// so the box average is (1 − ∏ₖ mean(s over [cₖ − hₖ, cₖ + hₖ]))/2, each mean from s's
/// triangle-wave integral.
template <class S>
S solid_checker_box(const Vec3<S>& centre, const Vec3<S>& half_extents);

/// The pixel's footprint as an axis-aligned box in (u, v, w): half-extents ½(|J_0k| + |J_1k|),
/// the bounding box of the image of the unit pixel (the 3-D analogue of §1.11's rectangle).
template <class S>
Vec3<S> footprint_half_extents(const SolidFootprint<S>& f) {
  return f.duvw_dij.cwiseAbs().colwise().sum() / S(2);
}

struct SolidSample {
  double value = 0;
  Status status = Status::ok;  ///< no_derivatives: point-sampled; non_finite_input: value 0
};

/// The solid checker filtered over the footprint of J = ∂(u,v,w)/∂(i,j).
template <class S>
SolidSample filtered_solid_checker(const Vec3<S>& uvw, const SolidTextureJacobian<S>& j);

}  // namespace dgtex
