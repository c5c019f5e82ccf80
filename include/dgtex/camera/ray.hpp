// Rays from screen points and through world points (seed §5), with the corrected case
// analysis of formulas.md §5.1.
//
// With B = A⁻¹, b_r the spatial part of B's row r and b_r3 its last entry:
//   c = [i j 1]·B_{rows 0,1,3} = [c_xyz c_w],  e = b_2 / b23 (the eye),  p0 = c_xyz / c_w (the
//   near-plane point, k = 0), and x(k) = (k b_2 + c_xyz) / (k b23 + c_w).
// | case | condition          | ray                              | camera                       |
// | 1    | b23 ≠ 0, c_w ≠ 0   | e + t (c_xyz − c_w e)            | perspective                  |
// | 2    | b23 = 0, c_w ≠ 0   | p0 + t b_2                       | orthographic, oblique        |
// | 3    | b23 ≠ 0, c_w = 0   | e + t c_xyz                      | reverse-Z, infinite far (the |
// |      |                    |                                  | seed prints b23 = 0: wrong)  |
// | 4    | b23 = 0, c_w = 0   | none: the screen line is at infinity (Status::at_infinity)    |
// Directions are returned unit length and oriented into the scene (towards increasing w_s,
// i.e. points with t > 0 are in front of the eye).
#pragma once

#include "dgtex/camera/camera.hpp"

namespace dgtex {

enum class RayCase { perspective = 1, parallel = 2, reverse_infinite = 3, none = 4 };

template <class S>
struct Ray {
  Vec3<S> origin = Vec3<S>::Zero();     ///< e (cases 1, 3) or p0 (case 2)
  Vec3<S> direction = Vec3<S>::Zero();  ///< unit, into the scene
  RayCase ray_case = RayCase::none;
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

/// The intermediate row c = [i j 1]·B_{rows 0,1,3} (§5).
template <class S>
Vec4<S> screen_row(const Camera<S>& camera, Vec2<S> ij);

/// The ray through screen point (i, j) (§5.1, the general recipe of formulas.md).
template <class S>
Ray<S> ray_from_screen(const Camera<S>& camera, Vec2<S> ij);

/// The world point at screen (i, j) and depth k: [i j k 1]·B, dehomogenised (§5).
/// nullopt where it is at infinity (w = 0).
template <class S>
std::optional<Vec3<S>> unproject(const Camera<S>& camera, Vec2<S> ij, S k);

/// §5.2: x = e + t (c_xyz − c_w e) with t = 1/(b23 k + c_w) and k = (1 − c_w t)/(b23 t).
template <class S>
S ray_parameter_52(const Camera<S>& camera, Vec2<S> ij, S k);
template <class S>
S depth_from_ray_parameter_52(const Camera<S>& camera, Vec2<S> ij, S t);
/// §5.3: x = p0 + t (b_2 − b23 p0) with t = k/(b23 k + c_w) and k = c_w t/(1 − b23 t).
template <class S>
S ray_parameter_53(const Camera<S>& camera, Vec2<S> ij, S k);
template <class S>
S depth_from_ray_parameter_53(const Camera<S>& camera, Vec2<S> ij, S t);

/// §5.4: the ray from the eye's side through a world point x0, as x0 + t·direction with
/// direction ∝ ∂x/∂k = (b_2 − b23 x0)/w (unit, into the scene). behind_eye when w ≤ 0.
template <class S>
Ray<S> ray_through_world_point(const Camera<S>& camera, const Vec3<S>& x0);

}  // namespace dgtex
