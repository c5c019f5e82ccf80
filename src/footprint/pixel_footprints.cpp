#include "dgtex/footprint/pixel_footprints.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/math/finite.hpp"
#include "internal/derivative_input.hpp"
#include "internal/dispatch.hpp"
#include "internal/transpose_avx2.hpp"

namespace dgtex {

template <class S>
CameraRays<S> camera_rays(const Camera<S>& camera) {
  CameraRays<S> r;
  r.camera = camera;
  // The case is the camera's, not the pixel's: ray_from_screen() at the image centre (or at
  // (0, 0) for a camera without an image size) says which family its rays form.
  const Ray<S> ray = ray_from_screen(camera, Vec2<S>(S(camera.width) / 2, S(camera.height) / 2));
  if (!ray.valid()) {
    r.status = ray.status;
    return r;
  }
  const Mat4<S>& b = camera.world_from_screen;
  if (ray.ray_case == RayCase::parallel) {
    r.ray_case = RayCase::parallel;
    r.direction0 = b.template block<1, 3>(2, 0);
    return r;
  }
  // Pinhole: d = c_xyz − c_w e with c = i b_0 + j b_1 + b_3 (§5.1 cases 1 and 3 in one form:
  // in case 3, c_w = 0 and d = c_xyz).
  r.ray_case = RayCase::perspective;
  r.eye = ray.origin;
  r.ddirection << b.template block<1, 3>(0, 0) - b(0, 3) * r.eye,
      b.template block<1, 3>(1, 0) - b(1, 3) * r.eye;
  r.direction0 = b.template block<1, 3>(3, 0) - b(3, 3) * r.eye;
  return r;
}

template <class S>
PixelFootprint<S> reference_pixel_footprint(const CameraRays<S>& rays,
                                            const SurfaceDerivatives<S>& d, Vec2<S> ij) {
  PixelFootprint<S> p;
  const auto fail = [&p](Status why) {
    p.footprint.status = why;
    return p;
  };
  if (!rays.valid()) return fail(rays.status);
  if (!all_finite<S>(ij, d.position, d.dpdu, d.dpdv)) return fail(Status::non_finite_input);
  const S ws = d.position.homogeneous().dot(rays.camera.screen_from_world.col(3));
  if (!(std::abs(ws) > S(0))) return fail(Status::at_infinity);
  if (ws < S(0)) return fail(Status::behind_eye);
  const RayDifferentials<S> rd = camera_ray_differentials(rays.camera, ij);  // §6
  if (!rd.valid()) return fail(rd.status);
  const Vec3<S> cross = d.dpdu.cross(d.dpdv);
  if (!(cross.squaredNorm() >
        S(64) * std::numeric_limits<S>::epsilon() * d.dpdu.squaredNorm() * d.dpdv.squaredNorm()))
    return fail(Status::degenerate_tangents);
  Mat23<S> tangents;
  tangents << d.dpdu, d.dpdv;
  p.footprint =
      make_footprint(jacobian_at_hit(rd, d.position, Vec3<S>(cross.normalized()), tangents));
  if (p.footprint.valid()) p.ellipse = p.footprint.ellipse();  // §1.10
  return p;
}

namespace {

/// The chain for N pixels in lockstep: straight-line arithmetic over lanes, selects only, so
/// that it vectorises across the pixels. `ok[k]` is 1 where lane k passed every check the
/// reference makes (in front, tangents independent, not grazing, everything finite).
template <bool Pinhole, class S, int N, class In>
void lanes(const CameraRays<S>& rays, const In& d, const S (&pi)[N], const S (&pj)[N],
           S (&__restrict jac)[4][N], S (&__restrict ell)[4][N], S (&__restrict ok)[N]) {
  constexpr S kEps = S(64) * std::numeric_limits<S>::epsilon();
  // σ₁ below which the squares in the ellipse may have underflowed: √(min normal)/ε.
  const S kTiny = std::sqrt(std::numeric_limits<S>::min()) / std::numeric_limits<S>::epsilon();
  const Mat4<S>& a = rays.camera.screen_from_world;
  const Mat4<S>& b = rays.camera.world_from_screen;
  const S a03 = a(0, 3), a13 = a(1, 3), a23 = a(2, 3), a33 = a(3, 3);
  const Vec3<S> e = rays.eye, d0 = rays.direction0;
  const Vec3<S> di = rays.ddirection.row(0), dj = rays.ddirection.row(1);
  for (int k = 0; k < N; ++k) {
    const S x0 = d.position(0, k), x1 = d.position(1, k), x2 = d.position(2, k);
    const S xu0 = d.dpdu(0, k), xu1 = d.dpdu(1, k), xu2 = d.dpdu(2, k);
    const S xv0 = d.dpdv(0, k), xv1 = d.dpdv(1, k), xv2 = d.dpdv(2, k);
    const S i = pi[k], j = pj[k];
    // N = x_u × x_v, and the dual basis (x_v × N, N × x_u)/|N|² of the tangent plane.
    const S c0 = xu1 * xv2 - xu2 * xv1, c1 = xu2 * xv0 - xu0 * xv2, c2 = xu0 * xv1 - xu1 * xv0;
    const S nn = c0 * c0 + c1 * c1 + c2 * c2;
    const S g00 = xu0 * xu0 + xu1 * xu1 + xu2 * xu2, g11 = xv0 * xv0 + xv1 * xv1 + xv2 * xv2;
    const S p0 = xv1 * c2 - xv2 * c1, p1 = xv2 * c0 - xv0 * c2, p2 = xv0 * c1 - xv1 * c0;
    const S q0 = c1 * xu2 - c2 * xu1, q1 = c2 * xu0 - c0 * xu2, q2 = c0 * xu1 - c1 * xu0;
    const S ws = x0 * a03 + x1 * a13 + x2 * a23 + a33;  // w_s > 0: in front of the eye
    // The ray's direction at (i, j), and the wavefront's spread X = ∂x/∂(i,j) at the hit (§6).
    const S dx = Pinhole ? i * di(0) + j * dj(0) + d0(0) : d0(0);
    const S dy = Pinhole ? i * di(1) + j * dj(1) + d0(1) : d0(1);
    const S dz = Pinhole ? i * di(2) + j * dj(2) + d0(2) : d0(2);
    const S dn = dx * c0 + dy * c1 + dz * c2, inv_dn = S(1) / dn, inv_nn = S(1) / nn;
    S xi0, xi1, xi2, xj0, xj1, xj2;
    if constexpr (Pinhole) {
      // x = e + s d: s = (x − e)·N / (d·N), and X = s ∂d/∂(i,j).
      const S s = ((x0 - e(0)) * c0 + (x1 - e(1)) * c1 + (x2 - e(2)) * c2) * inv_dn;
      xi0 = s * di(0), xi1 = s * di(1), xi2 = s * di(2);
      xj0 = s * dj(0), xj1 = s * dj(1), xj2 = s * dj(2);
    } else {
      // o = p0 = c_xyz / c_w, X = ∂p0/∂(i,j) = (b_r,xyz − b_r3 p0)/c_w; d = b_2.
      const S inv_cw = S(1) / (i * b(0, 3) + j * b(1, 3) + b(3, 3));
      const S o0 = (i * b(0, 0) + j * b(1, 0) + b(3, 0)) * inv_cw;
      const S o1 = (i * b(0, 1) + j * b(1, 1) + b(3, 1)) * inv_cw;
      const S o2 = (i * b(0, 2) + j * b(1, 2) + b(3, 2)) * inv_cw;
      xi0 = (b(0, 0) - b(0, 3) * o0) * inv_cw, xi1 = (b(0, 1) - b(0, 3) * o1) * inv_cw;
      xi2 = (b(0, 2) - b(0, 3) * o2) * inv_cw;
      xj0 = (b(1, 0) - b(1, 3) * o0) * inv_cw, xj1 = (b(1, 1) - b(1, 3) * o1) * inv_cw;
      xj2 = (b(1, 2) - b(1, 3) * o2) * inv_cw;
    }
    // §8: slide along d onto the tangent plane, X_h = X − (X·N)/(d·N) d; then J = X_h Tᵀ G⁻¹
    // through the dual basis.
    const S ai = (xi0 * c0 + xi1 * c1 + xi2 * c2) * inv_dn;
    const S aj = (xj0 * c0 + xj1 * c1 + xj2 * c2) * inv_dn;
    const S hi0 = xi0 - ai * dx, hi1 = xi1 - ai * dy, hi2 = xi2 - ai * dz;
    const S hj0 = xj0 - aj * dx, hj1 = xj1 - aj * dy, hj2 = xj2 - aj * dz;
    const S ui = (hi0 * p0 + hi1 * p1 + hi2 * p2) * inv_nn;
    const S vi = (hi0 * q0 + hi1 * q1 + hi2 * q2) * inv_nn;
    const S uj = (hj0 * p0 + hj1 * p1 + hj2 * p2) * inv_nn;
    const S vj = (hj0 * q0 + hj1 * q1 + hj2 * q2) * inv_nn;
    jac[0][k] = ui, jac[1][k] = vi, jac[2][k] = uj, jac[3][k] = vj;
    // §1.10: the one ellipse kernel. A footprint so large or so small that its squares leave
    // S's range fails the checks below (Inf, or σ₁ under kTiny) and goes to the reference,
    // which scales J first.
    const detail::EllipseScalars<S> el = detail::ellipse_scalars(ui, vi, uj, vj);
    const S s1 = el.major, s2 = el.minor;
    ell[0][k] = s1;
    ell[1][k] = s2;
    ell[2][k] = el.v0, ell[3][k] = el.v1;
    const S dd = dx * dx + dy * dy + dz * dz;
    // 0 exactly when all finite (JᵀJ can overflow where J does not: the axes are in it too)
    const S z = (ui + vi + uj + vj + s1 + s2 + el.v0 + el.v1) * S(0);
    ok[k] = ((ws > S(0)) & (nn > kEps * g00 * g11) & (dn * dn > kEps * kEps * dd * nn) &
             (s1 > kTiny) & (z == S(0)))
                ? S(1)
                : S(0);
  }
}

/// lanes() again, compiled for AVX2 (dispatch.hpp): the same operations, eight floats or four
/// doubles a register.
template <bool Pinhole, class S, int N, class In>
DGTEX_AVX2_KERNEL void lanes_avx2(const CameraRays<S>& rays, const In& d, const S (&pi)[N],
                                  const S (&pj)[N], S (&__restrict jac)[4][N],
                                  S (&__restrict ell)[4][N], S (&__restrict ok)[N]) {
  lanes<Pinhole>(rays, d, pi, pj, jac, ell, ok);
}

template <bool Pinhole, class S, int N, class In>
void dispatch_lanes(const CameraRays<S>& rays, const In& d, const S (&pi)[N], const S (&pj)[N],
                    S (&jac)[4][N], S (&ell)[4][N], S (&ok)[N]) {
  if constexpr (N > 1) {
    if (detail::use_avx2()) return lanes_avx2<Pinhole>(rays, d, pi, pj, jac, ell, ok);
  }
  lanes<Pinhole>(rays, d, pi, pj, jac, ell, ok);
}

/// Where a PixelFootprint<S>'s ellipse begins, in scalars, if the object has the layout the
/// transposed write-out assumes — J by column in scalars 0–3 (Eigen's order), the ellipse's
/// six scalars consecutive, the status in neither — else -1, and the write-out goes field by
/// field. Found once from an object's own addresses.
template <class S>
int ellipse_slot() {
  static const int slot = [] {
    const PixelFootprint<S> p;
    const auto at = [&](const void* x) {
      return reinterpret_cast<const char*>(x) - reinterpret_cast<const char*>(&p);
    };
    constexpr std::ptrdiff_t s = sizeof(S);
    const std::ptrdiff_t e = at(&p.ellipse.major_diameter), st = at(&p.footprint.status);
    const Mat2<S>& jac = p.footprint.duv_dij;
    const bool matches =
        at(&jac(0, 0)) == 0 && at(&jac(1, 0)) == s && at(&jac(0, 1)) == 2 * s &&
        at(&jac(1, 1)) == 3 * s && e % s == 0 && e >= 4 * s &&
        at(&p.ellipse.minor_diameter) == e + s && at(&p.ellipse.major_axis(0)) == e + 2 * s &&
        at(&p.ellipse.major_axis(1)) == e + 3 * s && at(&p.ellipse.minor_axis(0)) == e + 4 * s &&
        at(&p.ellipse.minor_axis(1)) == e + 5 * s &&
        e + 6 * s <= std::ptrdiff_t(sizeof(PixelFootprint<S>)) && st >= 4 * s &&
        (st + std::ptrdiff_t(sizeof(Status)) <= e || st >= e + 6 * s);
    return matches ? int(e / s) : -1;
  }();
  return slot;
}

#if DGTEX_HAS_AVX2_KERNELS
DGTEX_AVX2_KERNEL inline __m256d load_row(const double* p) {
  return _mm256_loadu_pd(p);
}
DGTEX_AVX2_KERNEL inline __m256 load_row(const float* p) {
  return _mm256_loadu_ps(p);
}
DGTEX_AVX2_KERNEL inline __m256d negated(__m256d x) {
  return _mm256_xor_pd(x, _mm256_set1_pd(-0.0));
}
DGTEX_AVX2_KERNEL inline __m256 negated(__m256 x) {
  return _mm256_xor_ps(x, _mm256_set1_ps(-0.0f));
}

/// A full block's J and ellipses written out by transposed tiles (transpose_avx2.hpp), a
/// register's worth of pixels at a time (4 doubles, 8 floats): J's four scalars, then the
/// ellipse's six as two overlapping tiles of four — σ₁, σ₂, the major axis; the major axis
/// again and the minor axis (−a₁, a₀: a sign flip, the same bits as negation). The status is
/// the caller's.
template <class S, int N>
DGTEX_AVX2_KERNEL void write_footprints_avx2(const S (&jac)[4][N], const S (&ell)[4][N], int e,
                                             PixelFootprint<S>* out) {
  constexpr int width = 32 / int(sizeof(S));
  static_assert(N % width == 0);
  for (int k0 = 0; k0 < N; k0 += width) {
    S* dst[width];
    for (int k = 0; k < width; ++k)
      dst[k] = reinterpret_cast<S*>(out + k0 + k);
    const auto a0 = load_row(ell[2] + k0), a1 = load_row(ell[3] + k0);
    const decltype(a0) j[4] = {load_row(jac[0] + k0), load_row(jac[2] + k0), load_row(jac[1] + k0),
                               load_row(jac[3] + k0)};
    const decltype(a0) first[4] = {load_row(ell[0] + k0), load_row(ell[1] + k0), a0, a1};
    const decltype(a0) second[4] = {a0, a1, negated(a1), a0};
    detail::store_transposed(j, dst, 0);
    detail::store_transposed(first, dst, e);
    detail::store_transposed(second, dst, e + 2);
  }
}
#endif

/// The lanes for the camera's ray family, then each of the first `count` pixels: its fast
/// result where lane k vouches for it, else the reference's.
template <class S, int N, class In>
void footprints(const CameraRays<S>& rays, const In& d, const S (&i)[N], const S (&j)[N], int count,
                PixelFootprint<S>* out) {
  count = std::clamp(count, 0, N);
  S jac[4][N], ell[4][N], ok[N] = {};
  if (rays.ray_case == RayCase::perspective)
    dispatch_lanes<true>(rays, d, i, j, jac, ell, ok);
  else if (rays.ray_case == RayCase::parallel)
    dispatch_lanes<false>(rays, d, i, j, jac, ell, ok);
  bool transposed = false;
#if DGTEX_HAS_AVX2_KERNELS
  if constexpr (N > 1) {  // (a camera of neither case ran no lanes: every pixel is the reference's)
    if (count == N &&
        (rays.ray_case == RayCase::perspective || rays.ray_case == RayCase::parallel) &&
        detail::tiled_footprint_write_out<S>()) {
      write_footprints_avx2(jac, ell, ellipse_slot<S>(), out);
      transposed = true;
    }
  }
#endif
  for (int k = 0; k < count; ++k) {
    PixelFootprint<S>& p = out[k];
    if (!(ok[k] == S(1))) {  // the rare path: the reference decides, and says why
      p = reference_pixel_footprint(rays, d.get(k), Vec2<S>(i[k], j[k]));
      continue;
    }
    p.footprint.status = Status::ok;
    if (transposed) continue;
    p.footprint.duv_dij << jac[0][k], jac[1][k], jac[2][k], jac[3][k];
    p.ellipse.major_diameter = ell[0][k];
    p.ellipse.minor_diameter = ell[1][k];
    p.ellipse.major_axis = Vec2<S>(ell[2][k], ell[3][k]);
    p.ellipse.minor_axis = Vec2<S>(-ell[3][k], ell[2][k]);
  }
}

}  // namespace

template <class S>
PixelFootprint<S> pixel_footprint(const CameraRays<S>& rays, const SurfaceDerivatives<S>& d,
                                  Vec2<S> ij) {
  const S i[1] = {ij(0)}, j[1] = {ij(1)};
  PixelFootprint<S> p;
  footprints(rays, detail::PointInput<S>{d}, i, j, 1, &p);  // d read in place
  return p;
}

template <class S>
void pixel_footprints_from_derivatives(const CameraRays<S>& rays,
                                       const DerivativeBlock<S, block_size<S>>& d,
                                       const S (&i)[block_size<S>], const S (&j)[block_size<S>],
                                       int count, PixelFootprint<S>* out) {
  footprints(rays, detail::BlockInput<S, block_size<S>>{d}, i, j, count, out);
}

template <class S>
bool detail::tiled_footprint_write_out() {
  return DGTEX_HAS_AVX2_KERNELS && detail::use_avx2() && ellipse_slot<S>() >= 0;
}

#define DGTEX_INSTANTIATE(S)                                                                     \
  template CameraRays<S> camera_rays(const Camera<S>&);                                          \
  template bool detail::tiled_footprint_write_out<S>();                                          \
  template PixelFootprint<S> reference_pixel_footprint(const CameraRays<S>&,                     \
                                                       const SurfaceDerivatives<S>&, Vec2<S>);   \
  template PixelFootprint<S> pixel_footprint(const CameraRays<S>&, const SurfaceDerivatives<S>&, \
                                             Vec2<S>);                                           \
  template void pixel_footprints_from_derivatives(                                               \
      const CameraRays<S>&, const DerivativeBlock<S, block_size<S>>&, const S(&)[block_size<S>], \
      const S(&)[block_size<S>], int, PixelFootprint<S>*);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
