// Projective mappings (seed §10) in the row convention: [Y W] = [x 1]·R, y = Y/W.
//   - apply_projective: the value and its Jacobian ∂y/∂x = (1/W)(R_{0..n−1,0..m−1} −
//     R_{0..n−1,m}·y) (§10.4, the pattern behind §5.4, §6, §7.1, §7.2 and §8);
//   - Heckbert's unit square → quadrilateral (§10.1) and quad → quad via the adjugate;
//   - 2-D → 3-D from three points (affine) and from four (projective, least-squares g, h for
//     non-planar quads: formulas.md §10.2's Gram recipe);
//   - the unit cube → a frustum (§10.3, with the corrected row 3 "h p3", not "g y3").
// The adjugate replaces the inverse where only the map up to scale matters (it exists for
// singular matrices too).
#pragma once

#include <array>
#include <optional>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/status.hpp"

namespace dgtex {

/// adj(M) for a 3×3 (M·adj M = det M·I), by cofactors. Defined for singular M.
template <class S>
Mat3<S> adjugate(const Mat3<S>& m) {
  Mat3<S> a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      a(r, c) = m(r1, c1) * m(r2, c2) - m(r1, c2) * m(r2, c1);
    }
  return a;
}

/// y = Y/W and ∂y/∂x (n×m) for [Y W] = [x 1]·R, R (n+1)×(m+1) (§10.4).
template <class S, int N, int M>
struct ProjectiveValue {
  Eigen::Matrix<S, 1, M> y = Eigen::Matrix<S, 1, M>::Zero();
  Eigen::Matrix<S, N, M> jacobian = Eigen::Matrix<S, N, M>::Zero();
  S w = S(0);
  Status status = Status::ok;  ///< at_infinity where W = 0
  bool valid() const { return status == Status::ok; }
};

template <int N, int M, class S>
ProjectiveValue<S, N, M> apply_projective(const Eigen::Matrix<S, N + 1, M + 1>& r,
                                          const Eigen::Matrix<S, 1, N>& x) {
  ProjectiveValue<S, N, M> out;
  const Eigen::Matrix<S, 1, M + 1> yw = x.homogeneous() * r;
  out.w = yw(M);
  if (!(std::abs(out.w) > S(0)) || !all_finite<S>(yw)) {
    out.status = all_finite<S>(yw) ? Status::at_infinity : Status::non_finite_result;
    return out;
  }
  out.y = yw.template head<M>() / out.w;
  out.jacobian = (r.template topLeftCorner<N, M>() - r.template block<N, 1>(0, M) * out.y) / out.w;
  return out;
}

/// §10.1 (Heckbert): R (3×3) with [x y q] = [s t 1]·R mapping the unit square's corners
/// (0,0), (1,0), (1,1), (0,1) to quad[0..3]. nullopt when three corners are collinear
/// (12 × 32 = 0) or an input is not finite. g = (01 × 32)/(12 × 32), h = (12 × 03)/(12 × 32).
template <class S>
std::optional<Mat3<S>> square_to_quad(const std::array<Vec2<S>, 4>& quad);

/// The inverse map quad → unit square, as the adjugate of square_to_quad.
template <class S>
std::optional<Mat3<S>> quad_to_square(const std::array<Vec2<S>, 4>& quad);

/// The projective map taking quad `from` to quad `to` corner by corner: R = R_from^adj R_to.
template <class S>
std::optional<Mat3<S>> quad_to_quad(const std::array<Vec2<S>, 4>& from,
                                    const std::array<Vec2<S>, 4>& to);

/// §10.2, three points: [x y z 1] = [u v 1]·R (3×4), affine, through (uv_k → p_k).
template <class S>
std::optional<Eigen::Matrix<S, 3, 4>> affine_2d_to_3d(const std::array<Vec2<S>, 3>& uv,
                                                      const std::array<Vec3<S>, 3>& p);

/// §10.2, four points: the unit square → the quad p0..p3 in 3-D, [X Y Z W] = [s t 1]·R (3×4),
/// with g, h by the least-squares Gram recipe (exact for planar quads, the best fit for
/// non-planar ones). nullopt for degenerate quads.
template <class S>
std::optional<Eigen::Matrix<S, 3, 4>> square_to_quad_3d(const std::array<Vec3<S>, 4>& p);

/// §10.3: the unit cube → the frustum with (0,0,0)→p0, (1,0,0)→p1, (0,1,0)→p2, (0,0,1)→p3,
/// (1,1,1)→p4; [X Y Z W] = [s t r 1]·R (4×4). f, g, h by Cramer's rule; nullopt when the
/// system is singular.
template <class S>
std::optional<Mat4<S>> cube_to_frustum(const std::array<Vec3<S>, 5>& p);

}  // namespace dgtex
