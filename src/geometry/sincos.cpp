// sin and cos of many values for the built-in surfaces' block derivatives, through glibc's
// libmvec where CMake found it (DGTEX_HAVE_LIBMVEC). Eigen 3.4 has vectorised sin/cos for
// float only, and in a baseline (SSE2) build only four floats at a time; libmvec has them for
// double and float, but glibc declares them (as `#pragma omp declare simd` variants of sin
// and cos) only under -ffast-math, which dgtex does not use. So dgtex calls libmvec's x86-64
// vector-ABI entry points directly:
//   - double: four in an AVX2 register where the CPU has it and the SIMD level allows
//     (dgtex/math/simd_level.hpp), else two in SSE registers; std::sin/cos for the rest;
//   - float: eight in an AVX2 register under the same condition (faster per value than
//     Eigen's four-float SSE sin + cos); otherwise the caller takes Eigen's.
//
// The AVX2 and SSE variants (and Eigen's) differ in the last bit for many arguments, so the
// built-in surfaces that take sines and cosines (sphere, cylinder, cone, torus) are not bit
// for bit the same under both SIMD levels — within a few ulp (tested); the kernels after
// them are.
#include <cmath>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "internal/dispatch.hpp"

#if DGTEX_HAVE_LIBMVEC
#include <immintrin.h>

extern "C" __m128d _ZGVbN2v_sin(__m128d);
extern "C" __m128d _ZGVbN2v_cos(__m128d);
// (Declared with the AVX2 target, as they are built: Clang passes __m256d only between
// functions that both have AVX.)
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_sin(__m256d);
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_cos(__m256d);
extern "C" [[gnu::target("avx2")]] __m256 _ZGVdN8v_sinf(__m256);
extern "C" [[gnu::target("avx2")]] __m256 _ZGVdN8v_cosf(__m256);
#endif

namespace dgtex::detail {

namespace {

#if DGTEX_HAVE_LIBMVEC && DGTEX_HAS_AVX2_KERNELS
/// The first n − n % 4 doubles (n − n % 8 floats), a register at a time (libmvec's AVX2
/// variants); each returns how many.
[[gnu::target("avx2")]] int sincos_avx2(const double* x, double* s, double* c, int n) {
  int k = 0;
  for (; k + 3 < n; k += 4) {
    const __m256d v = _mm256_loadu_pd(x + k);
    _mm256_storeu_pd(s + k, _ZGVdN4v_sin(v));
    _mm256_storeu_pd(c + k, _ZGVdN4v_cos(v));
  }
  return k;
}

[[gnu::target("avx2")]] int sincos_avx2(const float* x, float* s, float* c, int n) {
  int k = 0;
  for (; k + 7 < n; k += 8) {
    const __m256 v = _mm256_loadu_ps(x + k);
    _mm256_storeu_ps(s + k, _ZGVdN8v_sinf(v));
    _mm256_storeu_ps(c + k, _ZGVdN8v_cosf(v));
  }
  return k;
}
#endif

}  // namespace

bool sincos_floats_avx2(const float* x, float* s, float* c, int n) {
#if DGTEX_HAVE_LIBMVEC && DGTEX_HAS_AVX2_KERNELS
  if (n % 8 == 0 && use_avx2()) return sincos_avx2(x, s, c, n) == n;
#endif
  (void)x, (void)s, (void)c, (void)n;
  return false;
}

void sincos_doubles(const double* x, double* s, double* c, int n) {
  int k = 0;
#if DGTEX_HAVE_LIBMVEC
#if DGTEX_HAS_AVX2_KERNELS
  if (use_avx2()) k = sincos_avx2(x, s, c, n);
#endif
  for (; k + 1 < n; k += 2) {
    const __m128d v = _mm_loadu_pd(x + k);
    _mm_storeu_pd(s + k, _ZGVbN2v_sin(v));
    _mm_storeu_pd(c + k, _ZGVbN2v_cos(v));
  }
#endif
  for (; k < n; ++k)
    s[k] = std::sin(x[k]), c[k] = std::cos(x[k]);
}

}  // namespace dgtex::detail
