// User parametric surfaces: write only the position p(u,v); the first and second derivatives
// are computed exactly (to rounding) by nested forward-mode automatic differentiation with
// Eigen's AutoDiffScalar (the outer level differentiates the inner level's value and
// gradient, giving the Hessian).
//
//   auto saddle = dgtex::make_surface([](auto u, auto v) {
//     using T = decltype(u);
//     using std::sin;                        // ADL finds Eigen's overloads for AutoDiff
//     return dgtex::Vec3<T>(u, v, sin(u) * v);
//   });
//   dgtex::Neighborhood<double> nb = dgtex::neighborhood(saddle, 0.3, 0.4);
//
// The callable is invoked with T = a nested AutoDiffScalar; it must be generic in T and
// return Vec3<T>. Give intermediates the type T, not `auto`: AutoDiff expressions refer to
// temporaries and must not outlive the statement. Write constants as T(0.3) (not 0.3) so the
// same callable also works in float, where AutoDiff does not mix double and float. A float
// surface's derivatives are evaluated in double and rounded (Eigen vectorises AutoDiff over
// doubles, not floats: faster, and more accurate).
//
// make_simd_surface(p) is the same surface, evaluated for the batched calls (neighborhoods(),
// pixel_footprints()) simd_autodiff_width<S> points at a time: the callable is invoked with
// T = SimdAutoDiff2<S, W>, nested AutoDiff over SimdScalar<S, W> lanes
// (dgtex/math/simd_scalar.hpp), so one evaluation differentiates W points with SIMD arithmetic. The
// callable must then be branch-free in T — no if/?: on a value, no abs, min, max or normalized()
// (they do not compile with lanes, by design) — and may mix T with plain numbers (S(2) * u, T(0.5),
// 1 + u) as it can with AutoDiff2. One point at a time (neighborhood(), derivatives(u, v)) it is
// the same as make_surface(p). The results differ from make_surface's by the vectorised sin/cos's
// ulp or two, as the built-ins' block derivatives do (and in float by float rounding: the lanes
// compute in float).
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first
#include <utility>

#include "dgtex/geometry/surface_derivatives.hpp"
#include "dgtex/math/simd_scalar.hpp"

namespace dgtex {

/// The second-order forward-mode scalar used to evaluate user surfaces over (u,v).
template <class S>
using AutoDiff1 = Eigen::AutoDiffScalar<Eigen::Matrix<S, 2, 1>>;
template <class S>
using AutoDiff2 = Eigen::AutoDiffScalar<Eigen::Matrix<AutoDiff1<S>, 2, 1>>;

/// Seeds variable `index` (0 = u, 1 = v) of a 2-variable, second-order AutoDiff scalar.
template <class S>
AutoDiff2<S> autodiff_variable(S value, int index) {
  using Inner = AutoDiff1<S>;
  const Eigen::Matrix<S, 2, 1> zero = Eigen::Matrix<S, 2, 1>::Zero();
  AutoDiff2<S> x;
  x.value() = Inner(value, 2, index);
  x.derivatives() << Inner(S(index == 0), zero), Inner(S(index == 1), zero);
  return x;
}

namespace detail {
/// One coordinate of a nested AutoDiff result, read by the layout autodiff_variable() seeds:
/// value() = (p; x_u, x_v), derivatives()(0) = (x_u; x_uu, x_uv), derivatives()(1) =
/// (x_v; x_vu, x_vv). Calls put(f, x) with f the SurfaceDerivatives field in declaration order
/// (0 position, 1 x_u, 2 x_v, 3 x_uu, 4 x_uv, 5 x_vv) for each field present: a coordinate that
/// does not depend on (u,v) carries empty derivative vectors. Shared by the one-point and the
/// SIMD evaluations.
template <class AD, class Put>
void read_nested_autodiff(const AD& c, Put&& put) {
  put(0, c.value().value());
  if (c.value().derivatives().size() == 2) {
    put(1, c.value().derivatives()(0));
    put(2, c.value().derivatives()(1));
  }
  if (c.derivatives().size() == 2) {
    const auto& du = c.derivatives()(0).derivatives();
    const auto& dv = c.derivatives()(1).derivatives();
    if (du.size() == 2) put(3, du(0)), put(4, du(1));
    if (dv.size() == 2) put(5, dv(1));
  }
}
}  // namespace detail

/// SurfaceDerivatives of any generic callable p(u,v) by nested AutoDiff.
template <class S, class F>
SurfaceDerivatives<S> autodiff_derivatives(const F& p, S u, S v) {
  static_assert(
      std::is_same_v<std::decay_t<std::invoke_result_t<const F&, AutoDiff2<S>, AutoDiff2<S>>>,
                     Vec3<AutoDiff2<S>>>,
      "a surface callable must return Vec3<T> (a plain vector, not an Eigen expression)");
  const Vec3<AutoDiff2<S>> q = p(autodiff_variable(u, 0), autodiff_variable(v, 1));
  SurfaceDerivatives<S> d;
  Vec3<S>* const field[6] = {&d.position, &d.dpdu, &d.dpdv, &d.d2pdu2, &d.d2pdudv, &d.d2pdv2};
  for (int k = 0; k < 3; ++k)
    detail::read_nested_autodiff(q(k), [&](int f, S x) { (*field[f])(k) = x; });
  return d;
}

/// A parametric surface given only by its position callable.
template <class F>
struct UserSurface {
  F p;

  template <class T>
  auto position(const T& u, const T& v) const {
    return p(u, v);
  }
  template <class S>
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    if constexpr (std::is_same_v<S, float>) {
      // Evaluated in double and rounded: Eigen vectorises AutoDiff's 2-vectors of doubles (one
      // SSE register) but not of floats, so this is both faster and more accurate.
      return autodiff_derivatives(p, double(u), double(v)).template cast<float>();
    } else {
      return autodiff_derivatives(p, u, v);
    }
  }
};

template <class F>
UserSurface<F> make_surface(F p) {
  return UserSurface<F>{std::move(p)};
}

/// The lanes make_simd_surface() evaluates at once: 8 floats or 4 doubles, two SSE2 registers
/// or one AVX2 register a value (at 16 floats the nested AutoDiff's temporaries no longer fit
/// the registers).
template <class S>
inline constexpr int simd_autodiff_width = sizeof(S) == 4 ? 8 : 4;

/// The T a vectorised user surface is called with: AutoDiff2 over SimdScalar<S, N>, plus a
/// constructor from a plain number — T(0.3) takes one conversion to AutoDiff2<float> but two
/// to AutoDiff2 over lanes (number → lanes → inner AutoDiff), which C++ does not chain.
template <class S, int N>
struct SimdAutoDiff2 : AutoDiff2<SimdScalar<S, N>> {
  using Base = AutoDiff2<SimdScalar<S, N>>;
  using Base::Base;
  SimdAutoDiff2() = default;
  SimdAutoDiff2(const Base& b) : Base(b) {}
  template <class A>
  requires std::is_arithmetic_v<A> SimdAutoDiff2(A c)
      : Base(AutoDiff1<SimdScalar<S, N>>(SimdScalar<S, N>(c))) {}
};

namespace detail {
template <class T>
struct innermost_scalar {
  using type = T;
};
template <class D>
struct innermost_scalar<Eigen::AutoDiffScalar<D>> {
  using type = typename innermost_scalar<typename Eigen::internal::traits<
      typename Eigen::internal::remove_all<D>::type>::Scalar>::type;
};
template <class T>
inline constexpr bool is_simd_scalar = false;
template <class S, int N>
inline constexpr bool is_simd_scalar<SimdScalar<S, N>> = true;
/// An AutoDiff expression whose innermost scalar is lanes.
template <class D>
concept OverLanes = is_simd_scalar<typename innermost_scalar<Eigen::AutoDiffScalar<D>>::type>;

/// A plain number as the Real type of an AutoDiff over lanes (its value's type).
template <class D, class A>
auto as_real(A a) {
  using Real = typename Eigen::AutoDiffScalar<D>::Real;
  return Real(typename innermost_scalar<Eigen::AutoDiffScalar<D>>::type(a));
}
}  // namespace detail

// A plain number with an AutoDiff value over lanes (S(2) * u, u + 1, 1 / u): AutoDiff's own
// mixed operators take its Real type, which a number reaches only through two conversions.
#define DGTEX_MIXED_OPERATOR(OP)                                              \
  template <class A, class D>                                                 \
  requires(std::is_arithmetic_v<A> && detail::OverLanes<D>) auto operator OP( \
      A a, const Eigen::AutoDiffScalar<D>& x) {                               \
    return detail::as_real<D>(a) OP x;                                        \
  }                                                                           \
  template <class A, class D>                                                 \
  requires(std::is_arithmetic_v<A> && detail::OverLanes<D>) auto operator OP( \
      const Eigen::AutoDiffScalar<D>& x, A a) {                               \
    return x OP detail::as_real<D>(a);                                        \
  }
DGTEX_MIXED_OPERATOR(+)
DGTEX_MIXED_OPERATOR(-)
DGTEX_MIXED_OPERATOR(*)
// Real / x would consider the inner AutoDiff's member operator/ for x, whose return type
// does not compile across levels (a hard error, not a failed substitution): divide x's own
// type, evaluated here (the quotient refers to the numerator, a temporary).
template <class A, class D>
requires(std::is_arithmetic_v<A>&& detail::OverLanes<D>) auto operator/(
    A a, const Eigen::AutoDiffScalar<D>& x) {
  using Plain = Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject>;
  return Plain(Plain(detail::as_real<D>(a)) / x);
}
template <class A, class D>
requires(std::is_arithmetic_v<A>&& detail::OverLanes<D>) auto operator/(
    const Eigen::AutoDiffScalar<D>& x, A a) {
  return x / detail::as_real<D>(a);
}
#undef DGTEX_MIXED_OPERATOR

namespace detail {
/// An AutoDiff2-level expression over lanes: its value is an AutoDiff1 over lanes.
template <class D>
concept NestedOverLanes =
    OverLanes<D> && is_simd_scalar<typename Eigen::AutoDiffScalar<D>::Real::Scalar>;

/// sin or cos of a nested AutoDiff over lanes with one sincos of the lanes. Eigen's rule
/// (f(x) = f(a) + f'(a) dx, applied at both levels) evaluates four: sin and cos of the inner
/// value at each level, each a libmvec call in double (most of a double batch's time).
template <bool Sine, class D>
auto nested_sin_or_cos(const Eigen::AutoDiffScalar<D>& x) {
  using Inner = typename Eigen::AutoDiffScalar<D>::Real;  // AutoDiff1 over lanes
  using Lanes = typename Inner::Scalar;
  const Inner& a = x.value();
  Lanes s, c;
  sincos(a.value(), s, c);
  // f and f' at the inner level: sin → (s, c), cos → (c, −s); f'' = −f.
  const Lanes f = Sine ? s : c, df = Sine ? c : -s;
  const Inner f_a(f, a.derivatives() * df), df_a(df, a.derivatives() * (-f));
  Eigen::Matrix<Inner, 2, 1> derivatives = x.derivatives() * df_a;
  return Eigen::AutoDiffScalar<Eigen::Matrix<Inner, 2, 1>>(f_a, derivatives);
}
}  // namespace detail

template <class D>
requires detail::NestedOverLanes<D>
auto sin(const Eigen::AutoDiffScalar<D>& x) {
  return detail::nested_sin_or_cos<true>(x);
}
template <class D>
requires detail::NestedOverLanes<D>
auto cos(const Eigen::AutoDiffScalar<D>& x) {
  return detail::nested_sin_or_cos<false>(x);
}

/// atan2 of AutoDiff values over lanes, with fixed-size derivatives: Eigen's gives them a
/// dynamic size, which at the nested level allocates per call (and GCC 12 flags the temporaries
/// as used after free). Same formula, d atan2(a, b) = (b da − a db)/(a² + b²), at each level.
template <class DA, class DB>
requires(detail::OverLanes<DA>&& detail::OverLanes<DB>) auto atan2(
    const Eigen::AutoDiffScalar<DA>& a, const Eigen::AutoDiffScalar<DB>& b) {
  using Plain = Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<DA>::type::PlainObject>;
  using Value = typename Plain::Scalar;  // one level down: lanes, or AutoDiff1 over lanes
  Plain r;
  r.value() = atan2(a.value(), b.value());
  const Value h = a.value() * a.value() + b.value() * b.value();
  r.derivatives() = (a.derivatives() * b.value() - b.derivatives() * a.value()) / h;
  return r;
}

/// Seeds variable `index` (0 = u, 1 = v) of W points, x[first … first + W).
template <int W, class S, int N>
SimdAutoDiff2<S, W> simd_autodiff_variable(const S (&x)[N], int first, int index) {
  SimdScalar<S, W> value;
  for (int k = 0; k < W; ++k)
    value.set(k, x[first + k]);
  return autodiff_variable(value, index);
}

/// The derivatives of points [first, first + W) of a generic callable, on lanes. Flattened:
/// the nested AutoDiff is layers of small functions over 32-byte values, and left as calls they
/// cost several times the arithmetic; not inlined into the loop over a block's groups, where
/// two groups' temporaries interleaved would not fit the registers.
template <int W, class S, int N, class F>
[[gnu::flatten, gnu::noinline]] void simd_autodiff_lanes(const F& p, const S (&u)[N],
                                                         const S (&v)[N], int first,
                                                         DerivativeBlock<S, N>& d) {
  using T = SimdAutoDiff2<S, W>;
  const Vec3<T> q =
      p(simd_autodiff_variable<W>(u, first, 0), simd_autodiff_variable<W>(v, first, 1));
  S(*const field[6])[3][N] = {&d.position, &d.dpdu, &d.dpdv, &d.d2pdu2, &d.d2pdudv, &d.d2pdv2};
  for (int c = 0; c < 3; ++c)
    detail::read_nested_autodiff(q(c), [&](int f, const SimdScalar<S, W>& x) {
      for (int k = 0; k < W; ++k)
        (*field[f])[c][first + k] = x[k];
    });
}

/// The derivatives of N points of a generic callable, W at a time on lanes (N a multiple of W).
template <int W, class S, int N, class F>
void simd_autodiff_derivatives(const F& p, const S (&u)[N], const S (&v)[N],
                               DerivativeBlock<S, N>& d) {
  static_assert(N % W == 0, "whole lanes only");
  using T = SimdAutoDiff2<S, W>;
  static_assert(std::is_same_v<std::decay_t<std::invoke_result_t<const F&, T, T>>, Vec3<T>>,
                "a surface callable must return Vec3<T> (a plain vector, not an Eigen expression)");
  for (int first = 0; first < N; first += W)
    simd_autodiff_lanes<W>(p, u, v, first, d);
}

/// A user surface whose batched derivatives are evaluated on lanes (see the top of this file).
template <class F>
struct SimdUserSurface : UserSurface<F> {
  using UserSurface<F>::derivatives;
  template <class S, int N>
  requires(N % simd_autodiff_width<S> == 0) void derivatives(const S (&u)[N], const S (&v)[N],
                                                             DerivativeBlock<S, N>& d) const {
    simd_autodiff_derivatives<simd_autodiff_width<S>>(this->p, u, v, d);
  }
};

template <class F>
SimdUserSurface<F> make_simd_surface(F p) {
  return SimdUserSurface<F>{{std::move(p)}};
}

}  // namespace dgtex

namespace Eigen {
template <class S, int N>
struct NumTraits<dgtex::SimdAutoDiff2<S, N>>
    : NumTraits<dgtex::AutoDiff2<dgtex::SimdScalar<S, N>>> {};
}  // namespace Eigen
