// BezierPatch's block derivatives, compiled here so that they get an AVX2 instance (see
// dgtex/geometry/parametric_surfaces.hpp, detail::bezier_block_derivatives).
#include "../math/dispatch.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace dgtex {

namespace {

/// The header's arithmetic again, compiled for AVX2 (dispatch.hpp): the same operations, eight
/// floats or four doubles a register. Its output is __restrict for the vectoriser.
template <class S>
DGTEX_AVX2_KERNEL void block_derivatives_avx2(const BezierPatch<S>& patch,
                                              const S (&u)[block_size<S>],
                                              const S (&v)[block_size<S>],
                                              DerivativeBlock<S, block_size<S>>& __restrict d) {
  patch.block_derivatives_here(u, v, d);
}

}  // namespace

template <class S>
void detail::bezier_block_derivatives(const BezierPatch<S>& patch, const S (&u)[block_size<S>],
                                      const S (&v)[block_size<S>],
                                      DerivativeBlock<S, block_size<S>>& d) {
  if (detail::use_avx2())
    block_derivatives_avx2(patch, u, v, d);
  else
    patch.block_derivatives_here(u, v, d);
}

#define DGTEX_INSTANTIATE(S)                                                                       \
  template void detail::bezier_block_derivatives(const BezierPatch<S>&, const S(&)[block_size<S>], \
                                                 const S(&)[block_size<S>],                        \
                                                 DerivativeBlock<S, block_size<S>>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
