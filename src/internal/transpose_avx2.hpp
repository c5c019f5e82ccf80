// Writing structure-of-arrays lanes out as array-of-structures records with AVX2: a tile of
// (slot, point) transposed in registers, then one store per point. The batched kernels keep
// their results by component (one row of N lanes per field); their callers want one struct per
// point (Neighborhood, PixelFootprint). Field by field that is one load and one store per field
// and point — a fifth of a batched neighbourhood's time — where a transposed tile is one load
// per row and one store per point. Only for AVX2 kernels (dispatch.hpp).
#pragma once

#include "internal/dispatch.hpp"

#if DGTEX_HAS_AVX2_KERNELS
#include <immintrin.h>

namespace dgtex::detail {

/// rows[s] holds slot s of points 0…3: point k's four slots go to dst[k] + at, one store
/// (unpack, then swap 128-bit halves).
DGTEX_AVX2_KERNEL inline void store_transposed(const __m256d (&rows)[4], double* const* dst,
                                               int at) {
  const __m256d t0 = _mm256_unpacklo_pd(rows[0], rows[1]);
  const __m256d t1 = _mm256_unpackhi_pd(rows[0], rows[1]);
  const __m256d t2 = _mm256_unpacklo_pd(rows[2], rows[3]);
  const __m256d t3 = _mm256_unpackhi_pd(rows[2], rows[3]);
  _mm256_storeu_pd(dst[0] + at, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(dst[1] + at, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(dst[2] + at, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(dst[3] + at, _mm256_permute2f128_pd(t1, t3, 0x31));
}

/// rows[0…3] hold slots 0–3 of points 0…7: q[k] (k < 4) gets point k's four slots in its low
/// half and point k + 4's in its high half (unpack, then shuffle).
DGTEX_AVX2_KERNEL inline void transpose_4x8(const __m256* rows, __m256 (&q)[4]) {
  const __m256 t0 = _mm256_unpacklo_ps(rows[0], rows[1]);
  const __m256 t1 = _mm256_unpackhi_ps(rows[0], rows[1]);
  const __m256 t2 = _mm256_unpacklo_ps(rows[2], rows[3]);
  const __m256 t3 = _mm256_unpackhi_ps(rows[2], rows[3]);
  q[0] = _mm256_shuffle_ps(t0, t2, 0x44);
  q[1] = _mm256_shuffle_ps(t0, t2, 0xEE);
  q[2] = _mm256_shuffle_ps(t1, t3, 0x44);
  q[3] = _mm256_shuffle_ps(t1, t3, 0xEE);
}

/// rows[s] holds slot s of points 0…7: point k's eight slots go to dst[k] + at, one store.
DGTEX_AVX2_KERNEL inline void store_transposed(const __m256 (&rows)[8], float* const* dst, int at) {
  __m256 lo[4], hi[4];
  transpose_4x8(rows, lo);
  transpose_4x8(rows + 4, hi);
  for (int k = 0; k < 4; ++k) {
    _mm256_storeu_ps(dst[k] + at, _mm256_permute2f128_ps(lo[k], hi[k], 0x20));
    _mm256_storeu_ps(dst[k + 4] + at, _mm256_permute2f128_ps(lo[k], hi[k], 0x31));
  }
}

/// rows[s] holds slot s of points 0…7: point k's four slots go to dst[k] + at, one 16-byte
/// store.
DGTEX_AVX2_KERNEL inline void store_transposed(const __m256 (&rows)[4], float* const* dst, int at) {
  __m256 q[4];
  transpose_4x8(rows, q);
  for (int k = 0; k < 4; ++k) {
    _mm_storeu_ps(dst[k] + at, _mm256_castps256_ps128(q[k]));
    _mm_storeu_ps(dst[k + 4] + at, _mm256_extractf128_ps(q[k], 1));
  }
}

}  // namespace dgtex::detail

#endif
