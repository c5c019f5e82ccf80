// SimdScalar<S, N>: N values of S computed in lockstep, as one scalar type for Eigen — every
// arithmetic operation is one operation across the N lanes (GCC/Clang vector extensions), and
// the elementary functions are Eigen's vectorised ones where Eigen has them (float sin/cos,
// exp, log, tanh, …) or glibc's libmvec (double sin/cos), within 4 ulp of std:: (tested). One
// difference at the edges: Eigen's exp clamps its argument, so exp(−∞) is the smallest normal
// number, not 0. Its use: nested AutoDiff over SimdScalar differentiates a user surface at N
// points in one evaluation (make_simd_surface(), autodiff_surface.hpp).
//
// Deliberately without comparisons: lanes may disagree, so code that branches on a value
// (if, ?:, abs, min, max, normalized()) does not compile with it, rather than silently taking
// one lane's branch for all.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace dgtex {

namespace detail {
/// sin and cos of n doubles: glibc's libmvec four (AVX2) or two (SSE) at a time where dgtex
/// was built with it (within 4 ulp of std::sin/cos, tested), else std::sin/cos.
void sincos_doubles(const double* x, double* s, double* c, int n);

/// sin and cos of n floats, eight at a time with libmvec's AVX2 variant, if dgtex was built
/// with libmvec, the CPU has AVX2, the SIMD level allows it and n is a multiple of 8 (within
/// 2 ulp of std::sin/cos, tested); false, and nothing written, otherwise.
bool sincos_floats_avx2(const float* x, float* s, float* c, int n);

/// sin and cos of N angles at once (src/geometry/sincos.cpp): for float, libmvec's AVX2
/// variant where sincos_floats_avx2() can, else Eigen's vectorised sin/cos (within 2 ulp of
/// std::sin/cos, tested); Eigen 3.4 does not vectorise them for double, which goes through
/// sincos_doubles(). Flattened: GCC otherwise leaves Eigen's small packet primitives (pmadd,
/// pselect, …) as calls inside psincos, and the calls cost more than the arithmetic.
template <class S, int N>
[[gnu::flatten]] void sincos_block(const S (&x)[N], S (&s)[N], S (&c)[N]) {
  if constexpr (std::is_same_v<S, double>) {
    sincos_doubles(x, s, c, N);
  } else {
    if constexpr (std::is_same_v<S, float> && N % 8 == 0) {
      if (sincos_floats_avx2(x, s, c, N)) return;
    }
    const Eigen::Map<const Eigen::Array<S, N, 1>> a(x);
    Eigen::Map<Eigen::Array<S, N, 1>>{s} = a.sin();
    Eigen::Map<Eigen::Array<S, N, 1>>{c} = a.cos();
  }
}
}  // namespace detail

template <class S, int N>
struct SimdScalar {
  static_assert(std::is_floating_point_v<S> && N > 0 && (N & (N - 1)) == 0,
                "SimdScalar: a floating-point type and a power-of-two lane count");
  /// The lanes. Aligned to 16 bytes only (not to the vector's size), which is what Eigen's
  /// fixed-size storage guarantees its scalars; loads and stores are unaligned-safe.
  typedef S Lanes __attribute__((vector_size(N * sizeof(S)), aligned(16)));
  Lanes lanes;

  SimdScalar() = default;
  /// Every lane = x (implicit, so that constants mix with lanes as they do with S).
  template <class A>
  requires std::is_arithmetic_v<A> SimdScalar(A x) : lanes(Lanes{} + S(x)) {}

  S operator[](int k) const { return lanes[k]; }
  void set(int k, S x) { lanes[k] = x; }

#define DGTEX_SIMD_OPERATOR(OP)                                      \
  SimdScalar& operator OP##=(const SimdScalar& o) {                  \
    lanes OP## = o.lanes;                                            \
    return *this;                                                    \
  }                                                                  \
  friend SimdScalar operator OP(SimdScalar a, const SimdScalar& b) { \
    a.lanes OP## = b.lanes;                                          \
    return a;                                                        \
  }
  DGTEX_SIMD_OPERATOR(+)
  DGTEX_SIMD_OPERATOR(-)
  DGTEX_SIMD_OPERATOR(*)
  DGTEX_SIMD_OPERATOR(/)
#undef DGTEX_SIMD_OPERATOR
  friend SimdScalar operator-(SimdScalar a) {
    a.lanes = -a.lanes;
    return a;
  }
  friend SimdScalar operator+(const SimdScalar& a) {
    return a;
  }

  // Elementary functions, found by ADL (Eigen's AutoDiff calls them unqualified).
  /// Both at once, one call: AutoDiff's rules for sin and cos need both of the same value.
  friend void sincos(const SimdScalar& x, SimdScalar& s, SimdScalar& c) {
    detail::sincos_block(x.array(), s.array(), c.array());
  }
  friend SimdScalar sin(const SimdScalar& x) {
    SimdScalar s, c;
    sincos(x, s, c);
    return s;
  }
  friend SimdScalar cos(const SimdScalar& x) {
    SimdScalar s, c;
    sincos(x, s, c);
    return c;
  }
#define DGTEX_SIMD_FUNCTION(F)                         \
  friend SimdScalar F(const SimdScalar& x) {           \
    return x.map([](const auto& a) { return a.F(); }); \
  }
  DGTEX_SIMD_FUNCTION(tan)
  DGTEX_SIMD_FUNCTION(asin)
  DGTEX_SIMD_FUNCTION(acos)
  DGTEX_SIMD_FUNCTION(atan)
  DGTEX_SIMD_FUNCTION(sinh)
  DGTEX_SIMD_FUNCTION(cosh)
  DGTEX_SIMD_FUNCTION(tanh)
  DGTEX_SIMD_FUNCTION(exp)
  DGTEX_SIMD_FUNCTION(log)
#undef DGTEX_SIMD_FUNCTION
  /// Lane by lane: Eigen's float sqrt (EIGEN_FAST_MATH, its default) gives NaN for +∞.
  /// (Vectorised where the caller is compiled with -fno-math-errno, as dgtex is.)
  friend SimdScalar sqrt(const SimdScalar& x) {
    SimdScalar r;
    for (int k = 0; k < N; ++k)
      r.lanes[k] = std::sqrt(x.lanes[k]);
    return r;
  }
  friend SimdScalar atan2(const SimdScalar& y, const SimdScalar& x) {
    SimdScalar r;
    for (int k = 0; k < N; ++k)
      r.lanes[k] = std::atan2(y.lanes[k], x.lanes[k]);
    return r;
  }

 private:
  S* data() {
    return reinterpret_cast<S*>(&lanes);
  }
  const S* data() const {
    return reinterpret_cast<const S*>(&lanes);
  }
  /// The lanes as the S[N] the block functions (detail::sincos_block) take.
  S (&array())[N] {
    return *reinterpret_cast<S(*)[N]>(&lanes);
  }
  const S (&array() const)[N] {
    return *reinterpret_cast<const S(*)[N]>(&lanes);
  }

  template <class F>
  SimdScalar map(F f) const {
    SimdScalar r;
    Eigen::Map<Eigen::Array<S, N, 1>>(r.data()) =
        f(Eigen::Map<const Eigen::Array<S, N, 1>>(data()));
    return r;
  }
};

}  // namespace dgtex

namespace Eigen {
/// SimdScalar as an Eigen scalar: real, signed, its own Real type.
template <class S, int N>
struct NumTraits<dgtex::SimdScalar<S, N>> : GenericNumTraits<S> {
  using Real = dgtex::SimdScalar<S, N>;
  using NonInteger = Real;
  using Literal = Real;
  using Nested = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};
}  // namespace Eigen
