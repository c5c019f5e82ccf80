// Matrix norms of 2×2 and 2×3 Jacobians (seed §1.12, §1.16, §13), in the row convention of
// conventions.hpp: [du dv] = [di dj]·J, ‖J‖_p = max ‖x J‖_p / ‖x‖_p over row vectors x.
//
// Which norm to use for a circular (isotropic) footprint, from formulas.md §13:
//  - sigma1 (‖J‖₂, the ellipse's semi-major axis) is the smallest circle that contains the
//    pixel's ellipse: alias-free, maximal blur across the minor axis;
//  - heckbert (max row length) is exactly the OpenGL/D3D LOD scale ρ; always in
//    [σ₁/√2, σ₁], so it may under-filter by up to √2;
//  - sqrt_abs_det (√(σ₁σ₂)) is the area-matched circle;
//  - l1 and linf are each below σ₁ for ~14% of Jacobians: neither alone is conservative,
//    only max(L1, L∞) ≥ σ₁ always.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/enum_names.hpp"

namespace dgtex {

/// L1 norm in the row convention: the maximum absolute row sum (§13).
template <class S, int R, int C>
S norm_l1(const Eigen::Matrix<S, R, C>& j) {
  return j.cwiseAbs().rowwise().sum().maxCoeff();
}

/// L∞ norm in the row convention: the maximum absolute column sum (§13).
template <class S, int R, int C>
S norm_linf(const Eigen::Matrix<S, R, C>& j) {
  return j.cwiseAbs().colwise().sum().maxCoeff();
}

namespace detail {
/// 2ᵉ for e in S's normal range, from its exponent bits (ldexp is a library call).
template <class S>
S pow2(int e) {
  if constexpr (std::is_same_v<S, float>)
    return std::bit_cast<float>(std::uint32_t(e + 127) << 23);
  else
    return std::bit_cast<double>(std::uint64_t(e + 1023) << 52);
}

/// The exponent e of a power of two near J's largest |entry|, or 0 where no scaling is needed
/// (entries within 2^±(max_exponent/4), whose squares and pairwise products are in range, and
/// zero or non-finite J): the entries of J·2⁻ᵉ are below 4 in magnitude, so the squares and
/// products norms are built from neither overflow nor underflow, and scaling the result back
/// by 2ᵉ is exact — bit for bit the unscaled result wherever that was in range.
template <class Derived>
int scale_exponent(const Eigen::MatrixBase<Derived>& j) {
  using S = typename Derived::Scalar;
  constexpr int kSafe = std::numeric_limits<S>::max_exponent / 4;
  const S m = j.cwiseAbs().maxCoeff();
  if (!(m > S(0)) || !std::isfinite(m) || (m >= pow2<S>(-kSafe) && m <= pow2<S>(kSafe))) return 0;
  // Within the normal range both ways, so that 2^±e are normal numbers.
  const int limit = std::numeric_limits<S>::max_exponent - 2;
  return std::clamp(std::ilogb(m), -limit, limit);
}
}  // namespace detail

/// Heckbert's norm: the maximum row length, max_i √(Σ_j a_ij²) (§13; §1.12's printed
/// "max_i Σ_j √(a_ij²)" is just L1). For J = ∂(u,v)/∂(i,j) it is OpenGL's LOD scale ρ.
template <class S, int R, int C>
S norm_heckbert(const Eigen::Matrix<S, R, C>& j) {
  const int e = detail::scale_exponent(j);
  return (j * detail::pow2<S>(-e)).rowwise().norm().maxCoeff() * detail::pow2<S>(e);
}

/// The singular values σ₁ ≥ σ₂ ≥ 0: the semi-axes of the image of the unit circle.
template <class S>
struct SingularValues {
  S sigma1;
  S sigma2;
};

namespace detail {
/// √(a² + b²) without overflow or underflow: for float through double, whose range holds the
/// square of any float (cheaper than hypotf's scaling, and a texture lookup calls it twice).
template <class S>
S hypot(S a, S b) {
  if constexpr (std::is_same_v<S, float>)
    return float(std::sqrt(double(a) * double(a) + double(b) * double(b)));
  else
    return std::hypot(a, b);
}
}  // namespace detail

namespace detail {
/// The closed form below for [[a, b], [c, d]] in plain scalars and selects only, so that it
/// vectorises inside a loop over points; `hyp` is the caller's √(x² + y²) (the batched
/// footprint passes a plain one and sends out-of-range footprints to this one).
template <class S, class Hypot>
[[gnu::always_inline]] inline SingularValues<S> singular_values_2x2(S a, S b, S c, S d, Hypot hyp) {
  const S e = (a + d) / 2, f = (a - d) / 2, g = (c + b) / 2, h = (c - b) / 2;
  const S q = hyp(e, h), r = hyp(f, g);
  const S s1 = q + r, s2 = std::abs(q - r);
  // σ₂ from |det|/σ₁ when the ellipse is thin: avoids the cancellation in |q − r|.
  return {s1, ((s1 > S(0)) & (s2 < S(1e-2) * s1)) ? std::abs(a * d - b * c) / s1 : s2};
}
}  // namespace detail

/// Closed-form singular values of a 2×2 (no squaring of entries in σ₁, so no overflow or
/// cancellation; σ₂ from |det|/σ₁ when the ellipse is thin, its products kept in range by
/// detail::scale_exponent).
template <class S>
SingularValues<S> singular_values(const Mat2<S>& j) {
  const int e = detail::scale_exponent(j);
  const Mat2<S> m = j * detail::pow2<S>(-e);
  const SingularValues<S> sv = detail::singular_values_2x2(
      m(0, 0), m(0, 1), m(1, 0), m(1, 1), [](S x, S y) { return detail::hypot(x, y); });
  return {sv.sigma1 * detail::pow2<S>(e), sv.sigma2 * detail::pow2<S>(e)};
}

/// Singular values of a 2×3 (§1.16) from the 2×2 Gram matrix M = J Jᵀ, with
/// σ₁σ₂ = |row0 × row1| computed exactly rather than as det M = tr²-cancellation.
/// (Scaled by detail::scale_exponent first: the Gram matrix's squares stay in range.)
template <class S>
SingularValues<S> singular_values(const Mat23<S>& j) {
  const int e = detail::scale_exponent(j);
  const Vec3<S> r0 = j.row(0) * detail::pow2<S>(-e), r1 = j.row(1) * detail::pow2<S>(-e);
  const S m00 = r0.squaredNorm(), m11 = r1.squaredNorm(), m01 = r0.dot(r1);
  const S lambda1 = (m00 + m11) / 2 + detail::hypot((m00 - m11) / 2, m01);
  const S s1 = std::sqrt(lambda1);
  const S area = r0.cross(r1).norm();
  return {s1 * detail::pow2<S>(e), (s1 > S(0) ? area / s1 : S(0)) * detail::pow2<S>(e)};
}

/// ‖J‖₂ = σ₁, the spectral norm.
template <class S, int C>
S sigma1(const Eigen::Matrix<S, 2, C>& j) {
  return singular_values(j).sigma1;
}

/// σ₂, the ellipse's semi-minor axis.
template <class S, int C>
S sigma2(const Eigen::Matrix<S, 2, C>& j) {
  return singular_values(j).sigma2;
}

/// √(σ₁σ₂): the radius of the circle with the ellipse's area (√|det J| for a 2×2).
template <class S, int C>
S sqrt_area_scale(const Eigen::Matrix<S, 2, C>& j) {
  const int e = detail::scale_exponent(j);
  const Eigen::Matrix<S, 2, C> m = j * detail::pow2<S>(-e);
  if constexpr (C == 2) {
    return std::sqrt(std::abs(m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0))) * detail::pow2<S>(e);
  } else {
    const Vec3<S> r0 = m.row(0), r1 = m.row(1);
    return std::sqrt(r0.cross(r1).norm()) * detail::pow2<S>(e);
  }
}

/// The 2×2 "L2 norm" exactly as printed in the seed (§1.12 and §13):
/// √((|a00 + a11| + √((a00 + a11)² − 4 det J)) / 2).
/// INCORRECT — kept only so that its failure can be shown and tested: it is built from J's
/// eigenvalues, not its singular values; it is complex (nullopt here) for ~40% of random J and
/// off by up to 344% where real. Use sigma1().
template <class S>
std::optional<S> seed_printed_l2_incorrect(const Mat2<S>& j) {
  const S tr = j(0, 0) + j(1, 1);
  const S det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
  const S radicand = tr * tr - S(4) * det;
  if (radicand < S(0)) return std::nullopt;
  const S outer = (std::abs(tr) + std::sqrt(radicand)) / S(2);
  if (outer < S(0)) return std::nullopt;
  return std::sqrt(outer);
}

/// The norms that can size an isotropic footprint (§1.12, §13).
enum class Norm { l1, linf, heckbert, sigma1, sqrt_area };

/// The norms' names, as the CLI, scene files and bindings spell them.
inline constexpr std::array<NamedValue<Norm>, 5> kNormNames{{{"L1", Norm::l1},
                                                             {"Linf", Norm::linf},
                                                             {"heckbert", Norm::heckbert},
                                                             {"sigma1", Norm::sigma1},
                                                             {"area", Norm::sqrt_area}}};

/// Parses "L1", "Linf", "heckbert", "sigma1", "area" (case-sensitive): kNormNames.
inline std::optional<Norm> parse_norm(std::string_view name) {
  return parse_name(kNormNames, name);
}
inline std::string_view to_string(Norm n) {
  const std::string_view s = name_of(kNormNames, n);
  return s.empty() ? "unknown" : s;
}

/// The chosen norm of a 2×2 or 2×3 Jacobian.
template <class S, int C>
S norm(const Eigen::Matrix<S, 2, C>& j, Norm which) {
  switch (which) {
    case Norm::l1:
      return norm_l1(j);
    case Norm::linf:
      return norm_linf(j);
    case Norm::heckbert:
      return norm_heckbert(j);
    case Norm::sigma1:
      return sigma1(j);
    case Norm::sqrt_area:
      return sqrt_area_scale(j);
  }
  return sigma1(j);
}

}  // namespace dgtex
