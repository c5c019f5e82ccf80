#include "dgtex/geometry/neighborhood.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

#include "curvature_analysis.hpp"
#include "dgtex/math/small_matrix.hpp"
#include "internal/derivative_input.hpp"
#include "internal/dispatch.hpp"
#include "internal/transpose_avx2.hpp"

namespace dgtex {

namespace {

/// The slow paths' question: was it an input that was not finite?
template <class S>
bool inputs_finite(const SurfaceDerivatives<S>& d, Vec2<S> uv) {
  return all_finite<S>(uv, d.position, d.dpdu, d.dpdv, d.d2pdu2, d.d2pdudv, d.d2pdv2);
}

/// Why point k of a block failed (the rare path, scalar): the checks of the lane loop again,
/// this time asking which one.
template <class S>
Status failure(const SurfaceDerivatives<S>& d, Vec2<S> uv) {
  const S g00 = d.dpdu.squaredNorm(), g11 = d.dpdv.squaredNorm();
  const S scale = std::max(g00, g11), cross_len = d.dpdu.cross(d.dpdv).norm();
  if (cross_len > S(16) * std::numeric_limits<S>::epsilon() * scale &&
      scale < std::numeric_limits<S>::infinity())
    return inputs_finite(d, uv) ? Status::non_finite_result : Status::non_finite_input;
  return !inputs_finite(d, uv)                                ? Status::non_finite_input
         : !std::isfinite(cross_len) || !std::isfinite(scale) ? Status::non_finite_result
                                                              : Status::degenerate_tangents;
}

using detail::BlockInput;
using detail::PointInput;

/// The kernel's results per lane, before they are written out.
template <class S, int N>
struct Lanes {
  S n[3][N], g[3][N], dd[3][N], kg[N], hm[N], k1[N], k2[N], dir1[3][N], dir2[3][N], ok[N];
};

/// The kernel's arithmetic (§1.2–1.8), for N points in lockstep: straight-line arithmetic over
/// lanes — no calls, no branches, only selects — so that the compiler turns it into SIMD across
/// the N points (N = 1 is the one-point call). Nothing is checked up front: a non-finite or
/// degenerate input reaches |x_u × x_v| or D and fails the lane's check. The independent square
/// roots and reciprocals are issued together (1/det G next to √det G, not 1/√det G) because one
/// point's chain is latency-bound.
template <int N, class S, class In>
void lanes(const In& in, const S (&u)[N], const S (&v)[N], Lanes<S, N>& __restrict r) {
  constexpr S kEps = std::numeric_limits<S>::epsilon(), kInf = std::numeric_limits<S>::infinity();
  auto& [n, g, dd, kg, hm, k1, k2, dir1, dir2, ok] = r;
  for (int k = 0; k < N; ++k) {
    const S xu0 = in.dpdu(0, k), xu1 = in.dpdu(1, k), xu2 = in.dpdu(2, k);
    const S xv0 = in.dpdv(0, k), xv1 = in.dpdv(1, k), xv2 = in.dpdv(2, k);
    const S c0 = xu1 * xv2 - xu2 * xv1, c1 = xu2 * xv0 - xu0 * xv2, c2 = xu0 * xv1 - xu1 * xv0;
    const S det_g = c0 * c0 + c1 * c1 + c2 * c2;  // §1.6 with Lagrange: det G = |x_u × x_v|²
    const S g00 = xu0 * xu0 + xu1 * xu1 + xu2 * xu2, g11 = xv0 * xv0 + xv1 * xv1 + xv2 * xv2;
    const S g01 = xu0 * xv0 + xu1 * xv1 + xu2 * xv2;
    const S scale = g00 > g11 ? g00 : g11;
    const S cross_len = std::sqrt(det_g);
    const S inv_det_g = S(1) / det_g;  // in parallel with the square root, not after it
    const S inv_cross = cross_len * inv_det_g;
    const S inv_g00 = S(1) / g00;
    const S alpha = std::sqrt(inv_g00);  // 1/|x_u|
    // §1.2, n = x_u × x_v / |x_u × x_v|. §1.7, D = n·H (D_vu = D_uv), from the unnormalised
    // cross product so that D does not wait for the square root.
    const S n0 = c0 * inv_cross, n1 = c1 * inv_cross, n2 = c2 * inv_cross;
    const S d00 = (c0 * in.d2pdu2(0, k) + c1 * in.d2pdu2(1, k) + c2 * in.d2pdu2(2, k)) * inv_cross;
    const S d01 =
        (c0 * in.d2pdudv(0, k) + c1 * in.d2pdudv(1, k) + c2 * in.d2pdudv(2, k)) * inv_cross;
    const S d11 = (c0 * in.d2pdv2(0, k) + c1 * in.d2pdv2(1, k) + c2 * in.d2pdv2(2, k)) * inv_cross;
    const detail::PrincipalCurvatures<S> pc =  // §1.8, κ1 ≥ κ2
        detail::principal_curvatures(d00, d01, d11, g00, g01, inv_g00, inv_det_g, inv_cross);
    S d1[3], d2[3];
    detail::principal_directions({xu0, xu1, xu2}, alpha, {n0, n1, n2}, pc.v0, pc.v1, d1, d2);
    n[0][k] = n0, n[1][k] = n1, n[2][k] = n2;
    g[0][k] = g00, g[1][k] = g01, g[2][k] = g11;
    dd[0][k] = d00, dd[1][k] = d01, dd[2][k] = d11;
    kg[k] = pc.gaussian;
    hm[k] = pc.mean;
    k1[k] = pc.kappa1;
    k2[k] = pc.kappa2;
    for (int c = 0; c < 3; ++c)
      dir1[c][k] = d1[c], dir2[c][k] = d2[c];
    // Every computed field finite (x·0 = 0 exactly for finite x): position and uv are copies,
    // and every other input reaches D or |x_u × x_v|. Summed as a tree, not a chain.
    const S z = ((in.position(0, k) + in.position(1, k) + in.position(2, k) + u[k] + v[k]) * S(0) +
                 (d00 + d01 + d11) * S(0)) +
                ((pc.gaussian + pc.kappa1 + pc.kappa2) * S(0) +
                 (dir1[0][k] + dir1[1][k] + dir1[2][k]) * S(0));
    // Degenerate when |x_u × x_v| is rounding noise against the longer tangent: this catches
    // poles (one tangent → 0) as well as collapsed or parallel tangents.
    ok[k] = ((cross_len > S(16) * kEps * scale) & (scale < kInf) & (z == S(0))) ? S(1) : S(0);
  }
}

/// lanes() again, compiled for AVX2 (dispatch.hpp): the same operations, eight floats or four
/// doubles a register.
template <int N, class S, class In>
DGTEX_AVX2_KERNEL void lanes_avx2(const In& in, const S (&u)[N], const S (&v)[N],
                                  Lanes<S, N>& __restrict r) {
  lanes<N>(in, u, v, r);
}

/// The scalar fields a Neighborhood<S> begins with — position to direction2, 41 of them —
/// numbered in declaration order, matrices by row: position 0–2, normal 3–5, u 6, v 7, x_u 8–10,
/// x_v 11–13, the Hessian rows 14–22, G 23–26, D 27–30, K 31, H 32, κ1 33, κ2 34, direction1
/// 35–37, direction2 38–40.
constexpr int kFields = 41;

/// Where they sit in memory, scalar by scalar (-1: padding): Eigen stores matrices by column
/// and aligns a 2×2 matrix to 16 bytes, which leaves one scalar of padding before G, in float
/// as in double. The transposed write-out (below) is compiled for this layout and used only
/// if layout_matches() finds it in the object itself.
constexpr int kSlots = 42;
constexpr std::array<int, kSlots> kSlotField = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  11, 9,  12, 10, 13, 14, 15, 16, 17, 18, 19, 20,
    21, 22, -1, 23, 25, 24, 26, 27, 29, 28, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40};

/// Whether Neighborhood<S> has the layout kSlotField describes (found once from an object's own
/// addresses); otherwise the write-out goes field by field.
template <class S>
bool layout_matches() {
  static const bool matches = [] {
    Neighborhood<S> nb;
    const S* field[kFields];
    int i = 0;
    for (const Vec3<S>* x : {&nb.position, &nb.normal})
      for (int c = 0; c < 3; ++c)
        field[i++] = &(*x)(c);
    field[i++] = &nb.uv(0);
    field[i++] = &nb.uv(1);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c)
        field[i++] = &nb.tangents(r, c);
    for (const Vec3<S>& h : nb.hessian)
      for (int c = 0; c < 3; ++c)
        field[i++] = &h(c);
    for (const Mat2<S>* m : {&nb.metric, &nb.curvature})
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c)
          field[i++] = &(*m)(r, c);
    for (const S* x : {&nb.gaussian_curvature, &nb.mean_curvature, &nb.kappa1, &nb.kappa2})
      field[i++] = x;
    for (const Vec3<S>* x : {&nb.direction1, &nb.direction2})
      for (int c = 0; c < 3; ++c)
        field[i++] = &(*x)(c);
    const S* base = reinterpret_cast<const S*>(&nb);
    for (int m = 0; m < kSlots; ++m)
      if (kSlotField[m] >= 0 && field[kSlotField[m]] != base + m) return false;
    return sizeof(Neighborhood<S>) >= kSlots * sizeof(S);
  }();
  return matches;
}

/// The block's rows, by slot: slot M's N lanes are an input as it is, one of lanes()'s
/// results, or zeros for the padding — resolved at compile time, so that a tile's loads are
/// fixed offsets from three base addresses.
template <class S, int N>
struct SlotRows {
  const DerivativeBlock<S, N>& d;
  const S (&u)[N];
  const S (&v)[N];
  const Lanes<S, N>& r;

  template <int M>
  const S* row() const {
    static constexpr S kZeros[N] = {};
    constexpr int f = kSlotField[M];
    if constexpr (f < 0)
      return kZeros;
    else if constexpr (f < 3)
      return d.position[f];
    else if constexpr (f < 6)
      return r.n[f - 3];
    else if constexpr (f == 6)
      return u;
    else if constexpr (f == 7)
      return v;
    else if constexpr (f < 11)
      return d.dpdu[f - 8];
    else if constexpr (f < 14)
      return d.dpdv[f - 11];
    else if constexpr (f < 17)
      return d.d2pdu2[f - 14];
    else if constexpr (f < 20)
      return d.d2pdudv[f - 17];
    else if constexpr (f < 23)
      return d.d2pdv2[f - 20];
    else if constexpr (f < 27)
      return r.g[(f - 23 + 1) / 2];  // G = [g0 g1; g1 g2]
    else if constexpr (f < 31)
      return r.dd[(f - 27 + 1) / 2];
    else if constexpr (f == 31)
      return r.kg;
    else if constexpr (f == 32)
      return r.hm;
    else if constexpr (f == 33)
      return r.k1;
    else if constexpr (f == 34)
      return r.k2;
    else if constexpr (f < 38)
      return r.dir1[f - 35];
    else
      return r.dir2[f - 38];
  }
};

#if DGTEX_HAS_AVX2_KERNELS
/// Slots [M, M + 4) of points k0 … k0 + 3, transposed into one store per point.
template <int M>
DGTEX_AVX2_KERNEL void write_tile(const SlotRows<double, block_size<double>>& rows, int k0,
                                  double* const (&dst)[block_size<double>]) {
  const __m256d r[4] = {_mm256_loadu_pd(rows.template row<M>() + k0),
                        _mm256_loadu_pd(rows.template row<M + 1>() + k0),
                        _mm256_loadu_pd(rows.template row<M + 2>() + k0),
                        _mm256_loadu_pd(rows.template row<M + 3>() + k0)};
  detail::store_transposed(r, dst + k0, M);
}

/// Slots [M, M + 8) of points k0 … k0 + 7, transposed into one store per point.
template <int M>
DGTEX_AVX2_KERNEL void write_tile(const SlotRows<float, 16>& rows, int k0,
                                  float* const (&dst)[16]) {
  const __m256 r[8] = {
      _mm256_loadu_ps(rows.row<M>() + k0),     _mm256_loadu_ps(rows.row<M + 1>() + k0),
      _mm256_loadu_ps(rows.row<M + 2>() + k0), _mm256_loadu_ps(rows.row<M + 3>() + k0),
      _mm256_loadu_ps(rows.row<M + 4>() + k0), _mm256_loadu_ps(rows.row<M + 5>() + k0),
      _mm256_loadu_ps(rows.row<M + 6>() + k0), _mm256_loadu_ps(rows.row<M + 7>() + k0)};
  detail::store_transposed(r, dst + k0, M);
}

/// The slots after the last whole tile, one by one.
template <int Whole, class S, int N>
[[gnu::always_inline]] inline void write_tail(const SlotRows<S, N>& rows, S* const (&dst)[N]) {
  for (int k = 0; k < N; ++k) {
    [&]<int... L>(std::integer_sequence<int, L...>) {
      ((dst[k][Whole + L] = rows.template row<Whole + L>()[k]), ...);
    }
    (std::make_integer_sequence<int, kSlots - Whole>{});
  }
}

/// A full block's fields written out point by point by transposed tiles (transpose_avx2.hpp),
/// and the slots after the last whole tile one by one.
template <class S, int N, int... T>
DGTEX_AVX2_KERNEL void write_fields_avx2(const SlotRows<S, N>& rows, Neighborhood<S>* out,
                                         std::integer_sequence<int, T...>) {
  constexpr int width = 32 / int(sizeof(S));
  S* dst[N];
  for (int k = 0; k < N; ++k)
    dst[k] = reinterpret_cast<S*>(out + k);
  for (int k0 = 0; k0 < N; k0 += width) {
    (write_tile<T * width>(rows, k0, dst), ...);
  }
  write_tail<kSlots / width * width>(rows, dst);
}

/// The baseline's tiles (SSE2, every x86-64 CPU): slots [M, M + 2) of points k0, k0 + 1,
/// a 2×2 transpose.
template <int M>
void write_tile_sse2(const SlotRows<double, block_size<double>>& rows, int k0,
                     double* const (&dst)[block_size<double>]) {
  const __m128d a = _mm_loadu_pd(rows.template row<M>() + k0),
                b = _mm_loadu_pd(rows.template row<M + 1>() + k0);
  _mm_storeu_pd(dst[k0] + M, _mm_unpacklo_pd(a, b));
  _mm_storeu_pd(dst[k0 + 1] + M, _mm_unpackhi_pd(a, b));
}

/// Slots [M, M + 4) of points k0 … k0 + 3, a 4×4 transpose.
template <int M>
void write_tile_sse2(const SlotRows<float, 16>& rows, int k0, float* const (&dst)[16]) {
  __m128 r0 = _mm_loadu_ps(rows.row<M>() + k0), r1 = _mm_loadu_ps(rows.row<M + 1>() + k0);
  __m128 r2 = _mm_loadu_ps(rows.row<M + 2>() + k0), r3 = _mm_loadu_ps(rows.row<M + 3>() + k0);
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
  _mm_storeu_ps(dst[k0] + M, r0);
  _mm_storeu_ps(dst[k0 + 1] + M, r1);
  _mm_storeu_ps(dst[k0 + 2] + M, r2);
  _mm_storeu_ps(dst[k0 + 3] + M, r3);
}

/// write_fields_avx2() at the baseline's width.
template <class S, int N, int... T>
void write_fields_sse2(const SlotRows<S, N>& rows, Neighborhood<S>* out,
                       std::integer_sequence<int, T...>) {
  constexpr int width = 16 / int(sizeof(S));
  S* dst[N];
  for (int k = 0; k < N; ++k)
    dst[k] = reinterpret_cast<S*>(out + k);
  for (int k0 = 0; k0 < N; k0 += width)
    (write_tile_sse2<T * width>(rows, k0, dst), ...);
  write_tail<kSlots / width * width>(rows, dst);
}
#endif

/// The kernel (§1.2–1.8), for N points in lockstep: the inputs copied out, lanes(), then the
/// results written out; a lane that failed goes to the slow path, which finds out why.
template <int N, class S, class In>
void kernel(const In& in, const S (&u)[N], const S (&v)[N], int count, Neighborhood<S>* out) {
  // A full block on x86-64 is written out by transposed tiles after lanes() (see
  // write_fields_avx2, write_fields_sse2); otherwise field by field, and the inputs that are copied
  // as they are go out first: they do not wait for the chain, and storing them early overlaps the
  // stores with it (one point's kernel is latency-bound).
  bool transposed = false;
#if DGTEX_HAS_AVX2_KERNELS
  if constexpr (N > 1) transposed = count == N && detail::tiled_write_out<S>();
#endif
  if (!transposed) {
    for (int k = 0; k < count; ++k) {
      Neighborhood<S>& nb = out[k];
      nb.position = Vec3<S>(in.position(0, k), in.position(1, k), in.position(2, k));
      nb.uv = Vec2<S>(u[k], v[k]);
      nb.tangents << in.dpdu(0, k), in.dpdu(1, k), in.dpdu(2, k), in.dpdv(0, k), in.dpdv(1, k),
          in.dpdv(2, k);                                                           // §1.4
      nb.hessian[0] = Vec3<S>(in.d2pdu2(0, k), in.d2pdu2(1, k), in.d2pdu2(2, k));  // §1.5
      nb.hessian[1] = Vec3<S>(in.d2pdudv(0, k), in.d2pdudv(1, k), in.d2pdudv(2, k));
      nb.hessian[2] = Vec3<S>(in.d2pdv2(0, k), in.d2pdv2(1, k), in.d2pdv2(2, k));
    }
  }
  Lanes<S, N> r;
  if constexpr (N > 1) {
    if (detail::use_avx2())
      lanes_avx2<N>(in, u, v, r);
    else
      lanes<N>(in, u, v, r);
#if DGTEX_HAS_AVX2_KERNELS
    if (transposed) {
      const SlotRows<S, N> rows{in.d, u, v, r};
      if (detail::use_avx2())
        write_fields_avx2(rows, out, std::make_integer_sequence<int, kSlots / (32 / sizeof(S))>{});
      else
        write_fields_sse2(rows, out, std::make_integer_sequence<int, kSlots / (16 / sizeof(S))>{});
    }
#endif
  } else {
    lanes<N>(in, u, v, r);
  }
  const auto& [n, g, dd, kg, hm, k1, k2, dir1, dir2, ok] = r;
  for (int k = 0; k < count; ++k) {
    Neighborhood<S>& nb = out[k];
    nb.normal_source = NormalSource::tangent_cross;
    if (!(ok[k] == S(1))) {
      const Vec3<S> position = nb.position;
      const Vec2<S> uv = nb.uv;
      detail::make_invalid(nb, failure(in.get(k), uv), position, uv);
      continue;
    }
    nb.flipped = false;
    nb.status = Status::ok;
    if (transposed) continue;
    nb.normal = Vec3<S>(n[0][k], n[1][k], n[2][k]);
    nb.metric << g[0][k], g[1][k], g[1][k], g[2][k];  // §1.6, G = T Tᵀ
    nb.curvature << dd[0][k], dd[1][k], dd[1][k], dd[2][k];
    nb.gaussian_curvature = kg[k];
    nb.mean_curvature = hm[k];
    nb.kappa1 = k1[k];
    nb.kappa2 = k2[k];
    nb.direction1 = Vec3<S>(dir1[0][k], dir1[1][k], dir1[2][k]);
    nb.direction2 = Vec3<S>(dir2[0][k], dir2[1][k], dir2[2][k]);
  }
}

}  // namespace

template <class S>
Neighborhood<S> neighborhood_from_derivatives(const SurfaceDerivatives<S>& d, Vec2<S> uv) {
  const S u[1] = {uv(0)}, v[1] = {uv(1)};
  Neighborhood<S> nb;  // NRVO: no 200–400-byte copy
  kernel<1>(PointInput<S>{d}, u, v, 1, &nb);
  return nb;
}

template <class S>
void neighborhoods_from_derivatives(const DerivativeBlock<S, block_size<S>>& d,
                                    const S (&u)[block_size<S>], const S (&v)[block_size<S>],
                                    int count, Neighborhood<S>* out) {
  kernel<block_size<S>>(BlockInput<S, block_size<S>>{d}, u, v, std::clamp(count, 0, block_size<S>),
                        out);
}

template <class S>
bool detail::tiled_write_out() {
  return DGTEX_HAS_AVX2_KERNELS && layout_matches<S>();
}

template <class S>
Neighborhood<S> flip_orientation(const Neighborhood<S>& nb) {
  Neighborhood<S> f = nb;
  if (!nb.valid()) return f;
  f.normal = -nb.normal;
  f.curvature = -nb.curvature;
  f.mean_curvature = -nb.mean_curvature;
  f.kappa1 = -nb.kappa2;
  f.kappa2 = -nb.kappa1;
  // Keep (direction1, direction2, n) right-handed: d1' = d2, d2' = n' × d1' = d1.
  f.direction1 = nb.direction2;
  f.direction2 = nb.direction1;
  f.flipped = !nb.flipped;
  return f;
}

template <class S>
Mat2<S> inverse_metric(const Neighborhood<S>& nb) {
  if (!nb.valid()) return Mat2<S>::Zero();
  // det G = |x_u × x_v|² (Lagrange): no cancellation, unlike g00 g11 − g01².
  return adjugate(nb.metric) / nb.tangents.row(0).cross(nb.tangents.row(1)).squaredNorm();
}

template <class S>
Vec2<S> parameter_direction(const Neighborhood<S>& nb, const Vec3<S>& direction3d) {
  return direction3d * nb.tangents.transpose() * inverse_metric(nb);
}

template <class S>
Mat23<S> normal_derivatives(const Neighborhood<S>& nb) {
  return -nb.curvature * inverse_metric(nb) * nb.tangents;
}

template <class S>
Mat3<S> normal_gradient(const Neighborhood<S>& nb) {
  const Mat23<S> g_t = inverse_metric(nb) * nb.tangents;  // G⁻¹ T
  return -(g_t.transpose() * nb.curvature * g_t);         // W = −Tᵀ G⁻¹ D G⁻¹ T
}

template <class S>
Neighborhood<S> neighborhood_from_normal_field(const Vec3<S>& position, Vec2<S> uv,
                                               const Mat23<S>& tangents, const Mat23<S>& dn_duv,
                                               const Vec3<S>& side) {
  Neighborhood<S> nb;
  nb.normal_source = NormalSource::tangent_cross;
  if (!all_finite<S>(position, uv, tangents, dn_duv, side)) {
    detail::make_invalid(nb, Status::non_finite_input, position, uv);
    return nb;
  }
  const Vec3<S> xu = tangents.row(0), xv = tangents.row(1), cross = xu.cross(xv);
  const S g00 = xu.squaredNorm(), g11 = xv.squaredNorm(), g01 = xu.dot(xv);
  const S det_g = cross.squaredNorm();
  if (!(det_g > S(64) * std::numeric_limits<S>::epsilon() * g00 * g11)) {
    detail::make_invalid(nb, Status::degenerate_tangents, position, uv);
    return nb;
  }
  nb.position = position;
  nb.uv = uv;
  nb.tangents = tangents;
  nb.normal = cross / std::sqrt(det_g);
  nb.metric << g00, g01, g01, g11;
  // §3: D_ij = −x_i·n_j, symmetrised (a sampled normal field's derivative need not be), taken
  // w.r.t. x_u × x_v: the field's normal lies on `side`, and the flip below restores that.
  const S sign = nb.normal.dot(side) < S(0) ? S(-1) : S(1);
  const Mat2<S> xn = tangents * dn_duv.transpose();
  nb.curvature = -sign * (xn + xn.transpose()) / S(2);
  const S inv_cross = S(1) / std::sqrt(det_g);
  detail::analyse_curvature(nb, xu, g00, g01, inv_cross * inv_cross, inv_cross);
  nb.flipped = false;
  nb.status = detail::computed_fields_finite(nb) ? Status::ok : Status::non_finite_result;
  if (!nb.valid()) {
    detail::make_invalid(nb, nb.status, position, uv);
    return nb;
  }
  if (sign < S(0)) nb = flip_orientation(nb);  // to the field's side: `flipped` says so
  return nb;
}

#define DGTEX_INSTANTIATE(S)                                                                      \
  template Neighborhood<S> neighborhood_from_derivatives(const SurfaceDerivatives<S>&, Vec2<S>);  \
  template void neighborhoods_from_derivatives(const DerivativeBlock<S, block_size<S>>&,          \
                                               const S(&)[block_size<S>],                         \
                                               const S(&)[block_size<S>], int, Neighborhood<S>*); \
  template bool detail::tiled_write_out<S>();                                                     \
  template Neighborhood<S> flip_orientation(const Neighborhood<S>&);                              \
  template Vec2<S> parameter_direction(const Neighborhood<S>&, const Vec3<S>&);                   \
  template Mat23<S> normal_derivatives(const Neighborhood<S>&);                                   \
  template Mat2<S> inverse_metric(const Neighborhood<S>&);                                        \
  template Mat3<S> normal_gradient(const Neighborhood<S>&);                                       \
  template Neighborhood<S> neighborhood_from_normal_field(                                        \
      const Vec3<S>&, Vec2<S>, const Mat23<S>&, const Mat23<S>&, const Vec3<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
