// The camera model q = p·M·V·C·S (seed §4), in the row convention of conventions.hpp, with the
// builders for each factor and the pipeline's inverse B = A⁻¹ that rays and wavefronts use.
//
//   M  model → world       (any affine map)
//   V  world → camera      (rigid: look_at_view; det = +1)
//   C  camera → clip       (perspective, orthographic, plus oblique shear terms c20, c21)
//   S  NDC → screen pixels (screen_map: x_ndc ∈ [−1,1] → i ∈ [0,W], y_ndc → j ∈ [0,H])
// A = M·V·C·S maps [x y z 1] to [x_s y_s z_s w_s]; (i, j, k) = (x_s, y_s, z_s)/w_s.
//
// C carries c32 (formulas.md §4: the printed C, with only c33 in its last row, is singular
// for every perspective camera).
#pragma once

#include <optional>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/status.hpp"

namespace dgtex {

/// The whole pipeline: A = screen_from_model and B = A⁻¹ (exactly the inverse, not a scaled
/// adjugate: ray orientation relies on it, formulas.md §5.1).
template <class S>
struct Camera {
  Mat4<S> screen_from_world = Mat4<S>::Identity();  ///< A (q = p·A)
  Mat4<S> world_from_screen = Mat4<S>::Identity();  ///< B = A⁻¹ ([i j k 1]·B ∝ [x y z 1])
  int width = 0;                                    ///< image size in pixels (0 if unknown)
  int height = 0;
  Status status = Status::ok;  ///< singular when A has no inverse
  bool valid() const { return status == Status::ok; }
};

/// A camera from any A (M·V·C·S already multiplied). Invalid (singular) when A is singular
/// or not finite.
template <class S>
Camera<S> make_camera(const Mat4<S>& screen_from_world, int width = 0, int height = 0);

/// A camera from its four factors: A = M·V·C·S.
template <class S>
Camera<S> make_camera(const Mat4<S>& model, const Mat4<S>& view, const Mat4<S>& projection,
                      const Mat4<S>& screen, int width, int height);

/// V: world → camera for an eye at `eye` looking at `target`, `up` pointing up on screen
/// (camera y points down: y_cam = −up projected ⊥ the view direction). Rigid, det = +1.
/// nullopt when eye = target, up ∥ the view direction, or an input is not finite.
template <class S>
std::optional<Mat4<S>> look_at_view(const Vec3<S>& eye, const Vec3<S>& target, const Vec3<S>& up);

/// C: perspective with vertical field of view `fov_y` (radians), aspect = width/height,
/// near and far distances (0 < near < far): k = 0 at z = near, k = 1 at z = far, w = z.
/// Outside 0 < fov_y < π, aspect > 0, 0 < near < far < ∞: a matrix of NaN, so that a camera
/// made from it is invalid (non_finite_input), never quietly wrong.
template <class S>
Mat4<S> perspective_projection(S fov_y, S aspect, S near, S far);

/// C: orthographic over a width × height window (camera units), depth near..far → k ∈ [0,1].
/// Sizes ≤ 0, near ≥ far or anything not finite: a matrix of NaN (as perspective_projection).
template <class S>
Mat4<S> orthographic_projection(S width, S height, S near, S far);

/// C with oblique terms: adds c20, c21 (x_ndc += c20·z·(1/w), i.e. a lens shift for a
/// perspective camera, a shear for an orthographic one).
template <class S>
Mat4<S> oblique(Mat4<S> projection, S c20, S c21);

/// S: NDC → screen for a W×H image (§7.1.1's diagonal D with d30 = W/2, d31 = H/2); a
/// matrix of NaN for a size ≤ 0.
template <class S>
Mat4<S> screen_map(int width, int height);

/// The whole camera A = V·C·S of an eye at `eye` looking at `target` (look_at_view) for a
/// width × height image: perspective with vertical field of view `fov_y` (radians), or
/// orthographic `view_height` world units tall; aspect = width/height. What a scene file's camera
/// and dgtex.Camera.look_at() build. nullopt when look_at_view() is, or for a size ≤ 0.
template <class S>
std::optional<Camera<S>> look_at_perspective(const Vec3<S>& eye, const Vec3<S>& target,
                                             const Vec3<S>& up, S fov_y, int width, int height,
                                             S near = S(0.01), S far = S(1e4));
template <class S>
std::optional<Camera<S>> look_at_orthographic(const Vec3<S>& eye, const Vec3<S>& target,
                                              const Vec3<S>& up, S view_height, int width,
                                              int height, S near = S(0.01), S far = S(1e4));

/// The screen position of pixel (col, row)'s centre: (col + ½, row + ½).
template <class S>
Vec2<S> pixel_center(int col, int row) {
  return Vec2<S>(S(col) + S(0.5), S(row) + S(0.5));
}

/// A point's screen position (i, j), depth k and w_s = [x 1]·A_{:,3}.
template <class S>
struct ScreenPoint {
  Vec2<S> ij = Vec2<S>::Zero();
  S k = S(0);
  S w = S(0);  ///< > 0 in front of the eye; ≤ 0 behind it (status behind_eye / at_infinity)
  Status status = Status::ok;
  bool valid() const { return status == Status::ok; }
};

template <class S>
ScreenPoint<S> project(const Camera<S>& camera, const Vec3<S>& world);

}  // namespace dgtex
