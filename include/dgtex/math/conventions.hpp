// dgtex — the one place that owns the library's mathematical conventions.
//
// Every other header uses the aliases below and follows the rules stated here; nothing restates
// them. (Turkowski, "The Differential Geometry of Texture-Mapping and Shading", §0 of
// shared/design/formulas.md.)
//
// ┌──────────────────────────────────────────────────────────────────────────────────────────┐
// │ 1. ROW VECTORS.  A point is a 1×3 row p = [x y z]; homogeneous [x y z 1] is 1×4.          │
// │    Maps act on the right:  q = p · A.   A textbook (column-vector) matrix is the          │
// │    transpose of the one written here.  All vector aliases are Eigen *row* vectors.       │
// │                                                                                          │
// │ 2. JACOBIANS.  ∂(f_1..f_m)/∂(x_1..x_n) is n×m: row a holds ∂f/∂x_a, and                  │
// │         df = dx · J          (a row of differentials times the Jacobian).                │
// │    The chain rule therefore runs in pipeline order:  ∂c/∂a = (∂b/∂a)·(∂c/∂b).            │
// │    Example: the tangents T = ∂(x,y,z)/∂(u,v) are 2×3 with rows x_u, x_v.                  │
// │                                                                                          │
// │ 3. MATRIX NORMS in the row convention (§13):  L1 = max row |·| sum,                      │
// │    L∞ = max column |·| sum (the opposite of the column-vector textbooks).                │
// │                                                                                          │
// │ 4. CURVATURE SIGN.  κ = −dn·dx / dx·dx for a tangent displacement dx; equivalently       │
// │    k_n = u̇ D u̇ᵀ / u̇ G u̇ᵀ with D = n·H.  κ > 0 when the surface bends towards n.          │
// │    A sphere with its outward normal has κ = −1/R.  Flipping n flips D, H and every κ      │
// │    (K = det D / det G does not change).                                                  │
// │                                                                                          │
// │ 5. NORMAL ORIENTATION.  Parametric surfaces: n = x_u × x_v / |x_u × x_v|.  Implicit      │
// │    surfaces: n = ∇f / |∇f|.  The two can disagree on the same surface; every             │
// │    Neighborhood records which rule produced its normal (NormalSource) and whether it     │
// │    was flipped since.  All built-in closed surfaces have outward normals under both.     │
// │                                                                                          │
// │ 6. HESSIAN STORAGE.  x_uv = x_vu (C² surfaces): the 4×3 Hessian [x_uu; x_uv; x_vu; x_vv] │
// │    is stored as the three rows {x_uu, x_uv, x_vv}; code needing the 2×2 block copies     │
// │    x_uv into the x_vu slot (D_vu = D_uv).                                                │
// │                                                                                          │
// │ 7. TRANSFORM NAMES read destination_from_source; in the row convention a composition     │
// │    reads left to right along the pipeline:  screen_from_model = model·view·camera·screen │
// │    (q = p·M·V·C·S, §4).                                                                  │
// │                                                                                          │
// │ 8. SCREEN.  (i, j) are continuous pixel coordinates: origin at the image's top-left      │
// │    corner, i to the right, j downwards.  Pixel (col, row) covers [col, col+1) ×          │
// │    [row, row+1); its centre is (col + ½, row + ½).  A pixel is the unit square.          │
// │                                                                                          │
// │      (0,0) ──── i ────▶ (W,0)        camera space: right-handed, x right, y down,         │
// │        │   ┌───┐                     z forward (the camera looks along +z).  NDC         │
// │        j   │ ● │ centre (½,½)        x, y ∈ [−1, 1] map to i ∈ [0, W], j ∈ [0, H];       │
// │        ▼   └───┘                     depth k ∈ [0, 1] runs near → far; the eye is at     │
// │      (0,H)                           w = 0 (k = ±∞, §4).                                 │
// │                                                                                          │
// │ 9. TEXTURE SPACE.  (u, v) ∈ [0,1]² covers an image; u runs right along its columns and   │
// │    v runs UP: v = 0 is the bottom row, v = 1 the top (as in OBJ and OpenGL; glTF's and   │
// │    OpenImageIO's t runs down, t = 1 − v).  Texel (x, y) of a W×H image (row y = 0 at     │
// │    the top) has its centre at ((x + ½)/W, 1 − (y + ½)/H).  A tangent frame's sign w      │
// │    makes w · n × t run along +v; a glTF TANGENT's w is that sign unchanged (its normal   │
// │    maps' +Y is up in the image, = +v).                                                   │
// │                                                                                          │
// │ 10. DERIVATIVE NAMES read d<out>_d<in>: duv_dij = ∂(u,v)/∂(i,j) (= J), dpdu = ∂p/∂u,     │
// │    dorigin_dij, dndx, duvw_dij — the Jacobian of rule 2, its shape n(in)×m(out).         │
// └──────────────────────────────────────────────────────────────────────────────────────────┘
//
// Scalars: core functions are templates on the scalar S (float for speed, double for accuracy;
// user surfaces may also be evaluated on Eigen AutoDiffScalar). Explicit instantiations for
// float and double live in src/.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace dgtex {

template <class S>
using Vec2 = Eigen::Matrix<S, 1, 2>;  ///< 1×2 row vector, e.g. [u v], [du dv], [di dj]
template <class S>
using Vec3 = Eigen::Matrix<S, 1, 3>;  ///< 1×3 row vector, e.g. a point [x y z] or a normal
template <class S>
using Vec4 = Eigen::Matrix<S, 1, 4>;  ///< 1×4 homogeneous row vector [x y z w]

template <class S>
using Mat2 = Eigen::Matrix<S, 2, 2>;  ///< e.g. metric G, curvature D, J = ∂(u,v)/∂(i,j)
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;  ///< e.g. the implicit Hessian H_f, ∂(u,v,n)/∂(x,y,z)
template <class S>
using Mat4 = Eigen::Matrix<S, 4, 4>;  ///< camera pipeline matrices (§4)
template <class S>
using Mat23 = Eigen::Matrix<S, 2, 3>;  ///< e.g. tangents T = ∂(x,y,z)/∂(u,v), ∂(u,v,w)/∂(i,j)
template <class S>
using Mat32 = Eigen::Matrix<S, 3, 2>;  ///< e.g. ∂(u,v)/∂(x,y,z) of a functional map (§11)

}  // namespace dgtex
