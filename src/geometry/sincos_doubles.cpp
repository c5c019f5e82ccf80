// sin and cos of many doubles for the built-in surfaces' block derivatives. Eigen 3.4 has
// vectorised sin/cos for float only; glibc's libmvec has them for double, but glibc declares
// them (as `#pragma omp declare simd` variants of sin and cos) only under -ffast-math, which
// dgtex does not use. So dgtex calls libmvec's x86-64 vector-ABI entry points for two doubles
// in SSE registers directly, where CMake found them (DGTEX_HAVE_LIBMVEC); elsewhere, and for
// an odd last element, std::sin/cos.
#include <cmath>

#include "dgtex/geometry/parametric_surfaces.hpp"

#if DGTEX_HAVE_LIBMVEC
#include <emmintrin.h>

extern "C" __m128d _ZGVbN2v_sin(__m128d);
extern "C" __m128d _ZGVbN2v_cos(__m128d);
#endif

namespace dgtex::detail {

void sincos_doubles(const double* x, double* s, double* c, int n) {
  int k = 0;
#if DGTEX_HAVE_LIBMVEC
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
