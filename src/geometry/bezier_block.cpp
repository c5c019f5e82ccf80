// BezierPatch's block derivatives, compiled here so that they get an AVX2 instance (see
// dgtex/geometry/parametric_surfaces.hpp, detail::bezier_block_derivatives).
#include "dgtex/geometry/parametric_surfaces.hpp"
#include "internal/dispatch.hpp"

namespace dgtex {

namespace {

/// The header's block_derivatives_here(), four doubles at a time: for a block of eight, two
/// halves of four and a copy beat eight at once (the contraction's 36 rows of partial sums
/// per block spill at eight). Floats go whole.
template <class S>
[[gnu::always_inline]] inline void contract_block(const BezierPatch<S>& patch,
                                                  const S (&u)[block_size<S>],
                                                  const S (&v)[block_size<S>],
                                                  DerivativeBlock<S, block_size<S>>& __restrict d) {
  constexpr int n = block_size<S>, part = sizeof(S) == 8 ? 4 : n;
  if constexpr (part == n) {
    patch.block_derivatives_here(u, v, d);
  } else {
    for (int first = 0; first < n; first += part) {
      S up[part], vp[part];
      for (int k = 0; k < part; ++k)
        up[k] = u[first + k], vp[k] = v[first + k];
      DerivativeBlock<S, part> dp;
      patch.block_derivatives_here(up, vp, dp);
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < part; ++k) {
          d.position[c][first + k] = dp.position[c][k];
          d.dpdu[c][first + k] = dp.dpdu[c][k];
          d.dpdv[c][first + k] = dp.dpdv[c][k];
          d.d2pdu2[c][first + k] = dp.d2pdu2[c][k];
          d.d2pdudv[c][first + k] = dp.d2pdudv[c][k];
          d.d2pdv2[c][first + k] = dp.d2pdv2[c][k];
        }
    }
  }
}

/// The header's arithmetic again, compiled for AVX2 (dispatch.hpp): the same operations, eight
/// floats or four doubles a register. Its output is __restrict for the vectoriser.
template <class S>
DGTEX_AVX2_KERNEL void block_derivatives_avx2(const BezierPatch<S>& patch,
                                              const S (&u)[block_size<S>],
                                              const S (&v)[block_size<S>],
                                              DerivativeBlock<S, block_size<S>>& __restrict d) {
  contract_block(patch, u, v, d);
}

}  // namespace

template <class S>
void detail::bezier_block_derivatives(const BezierPatch<S>& patch, const S (&u)[block_size<S>],
                                      const S (&v)[block_size<S>],
                                      DerivativeBlock<S, block_size<S>>& d) {
  if (detail::use_avx2())
    block_derivatives_avx2(patch, u, v, d);
  else
    contract_block(patch, u, v, d);
}

#define DGTEX_INSTANTIATE(S)                                                                       \
  template void detail::bezier_block_derivatives(const BezierPatch<S>&, const S(&)[block_size<S>], \
                                                 const S(&)[block_size<S>],                        \
                                                 DerivativeBlock<S, block_size<S>>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
