// Affine maps from correspondences (seed §9): 2-D → N-D from three points and 3-D → N-D from
// four, [p] = [i j 1]·T (3×N) or [i j k 1]·T (4×N), and their Jacobians without the full
// solve (§9.1: rows differenced against the last correspondence, then a 2×2 or 3×3 solve).
// Solves use Eigen's LU; nullopt when the points are degenerate (collinear / coplanar).
#pragma once

#include <Eigen/LU>
#include <array>
#include <optional>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/finite.hpp"

namespace dgtex {

/// T (3×N) with [p_m] = [i_m j_m 1]·T for m = 0, 1, 2. `values` row m is p_m.
template <class S, int N>
std::optional<Eigen::Matrix<S, 3, N>> affine_map_2d(const std::array<Vec2<S>, 3>& ij,
                                                    const Eigen::Matrix<S, 3, N>& values) {
  Mat3<S> a;
  for (int m = 0; m < 3; ++m)
    a.row(m) << ij[m](0), ij[m](1), S(1);
  const Eigen::FullPivLU<Mat3<S>> lu(a);
  if (!all_finite<S>(a, values) || !lu.isInvertible()) return std::nullopt;
  return Eigen::Matrix<S, 3, N>(lu.solve(values));
}

/// T (4×N) with [p_m] = [i_m j_m k_m 1]·T for m = 0..3.
template <class S, int N>
std::optional<Eigen::Matrix<S, 4, N>> affine_map_3d(const std::array<Vec3<S>, 4>& ijk,
                                                    const Eigen::Matrix<S, 4, N>& values) {
  Mat4<S> a;
  for (int m = 0; m < 4; ++m)
    a.row(m) << ijk[m](0), ijk[m](1), ijk[m](2), S(1);
  const Eigen::FullPivLU<Mat4<S>> lu(a);
  if (!all_finite<S>(a, values) || !lu.isInvertible()) return std::nullopt;
  return Eigen::Matrix<S, 4, N>(lu.solve(values));
}

/// §9.1: ∂p/∂(i,j) (2×N) = [(i,j)_m − (i,j)_2]⁻¹_{m=0,1} · [p_m − p_2]_{m=0,1}.
template <class S, int N>
std::optional<Eigen::Matrix<S, 2, N>> affine_jacobian_2d(const std::array<Vec2<S>, 3>& ij,
                                                         const Eigen::Matrix<S, 3, N>& values) {
  Mat2<S> d;
  d << ij[0] - ij[2], ij[1] - ij[2];
  const Eigen::Matrix<S, 2, N> dp =
      values.template topRows<2>() - Eigen::Matrix<S, 2, 1>::Ones() * values.row(2);
  const Eigen::FullPivLU<Mat2<S>> lu(d);
  if (!all_finite<S>(d, dp) || !lu.isInvertible()) return std::nullopt;
  return Eigen::Matrix<S, 2, N>(lu.solve(dp));
}

/// §9.1: ∂p/∂(i,j,k) (3×N) = [(i,j,k)_m − (i,j,k)_3]⁻¹_{m=0..2} · [p_m − p_3]_{m=0..2}.
template <class S, int N>
std::optional<Eigen::Matrix<S, 3, N>> affine_jacobian_3d(const std::array<Vec3<S>, 4>& ijk,
                                                         const Eigen::Matrix<S, 4, N>& values) {
  Mat3<S> d;
  d << ijk[0] - ijk[3], ijk[1] - ijk[3], ijk[2] - ijk[3];
  const Eigen::Matrix<S, 3, N> dp =
      values.template topRows<3>() - Eigen::Matrix<S, 3, 1>::Ones() * values.row(3);
  const Eigen::FullPivLU<Mat3<S>> lu(d);
  if (!all_finite<S>(d, dp) || !lu.isInvertible()) return std::nullopt;
  return Eigen::Matrix<S, 3, N>(lu.solve(dp));
}

}  // namespace dgtex
