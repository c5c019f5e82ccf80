// The local Taylor data of a parametric surface p(u,v) at one (u,v): position, the tangents
// x_u, x_v (§1.4) and the three distinct rows of the Hessian x_uu, x_uv, x_vv (§1.5).
// Every surface — built-in analytic, autodiff user surface, mesh — reduces to this before the
// Neighborhood is computed from it, so the geometry is written once.
//
// DerivativeBlock is the same data for N points at once, stored by component (structure of
// arrays): the layout in which one SIMD instruction works on N points. The batched kernels
// (neighborhoods(), pixel_footprints()) fill and read it; a surface may fill it directly with
// a member `derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>&)`, e.g. to
// evaluate its sines and cosines N at a time; otherwise its scalar derivatives() is called per
// point.
#pragma once

#include "dgtex/math/conventions.hpp"

namespace dgtex {

template <class S>
struct SurfaceDerivatives {
  Vec3<S> position = Vec3<S>::Zero();  ///< p(u,v)
  Vec3<S> dpdu = Vec3<S>::Zero();      ///< x_u = ∂p/∂u
  Vec3<S> dpdv = Vec3<S>::Zero();      ///< x_v = ∂p/∂v
  Vec3<S> d2pdu2 = Vec3<S>::Zero();    ///< x_uu
  Vec3<S> d2pdudv = Vec3<S>::Zero();   ///< x_uv (= x_vu)
  Vec3<S> d2pdv2 = Vec3<S>::Zero();    ///< x_vv

  /// The same derivatives in another precision.
  template <class T>
  SurfaceDerivatives<T> cast() const {
    return {position.template cast<T>(), dpdu.template cast<T>(),    dpdv.template cast<T>(),
            d2pdu2.template cast<T>(),   d2pdudv.template cast<T>(), d2pdv2.template cast<T>()};
  }
};

/// The number of points a batched kernel processes together: 16 floats and 8 doubles (two AVX2
/// registers, four SSE2 ones), so that independent instruction chains hide each other's
/// latency (one point's chain of square roots and divisions is latency-bound); the smaller
/// blocks were slower in every batch benchmark (bench/RESULTS.md). The Bézier patch's
/// contraction, which spills at eight doubles, runs in halves of four
/// (src/geometry/bezier_block.cpp).
template <class S>
inline constexpr int block_size = sizeof(S) == 4 ? 16 : 8;

/// N points' derivatives by component: `dpdu[1][k]` is ∂y/∂u of point k.
template <class S, int N>
struct DerivativeBlock {
  S position[3][N] = {};
  S dpdu[3][N] = {};
  S dpdv[3][N] = {};
  S d2pdu2[3][N] = {};
  S d2pdudv[3][N] = {};
  S d2pdv2[3][N] = {};

  void set(int k, const SurfaceDerivatives<S>& d) {
    for (int c = 0; c < 3; ++c) {
      position[c][k] = d.position(c);
      dpdu[c][k] = d.dpdu(c);
      dpdv[c][k] = d.dpdv(c);
      d2pdu2[c][k] = d.d2pdu2(c);
      d2pdudv[c][k] = d.d2pdudv(c);
      d2pdv2[c][k] = d.d2pdv2(c);
    }
  }
  SurfaceDerivatives<S> get(int k) const {
    SurfaceDerivatives<S> d;
    for (int c = 0; c < 3; ++c) {
      d.position(c) = position[c][k];
      d.dpdu(c) = dpdu[c][k];
      d.dpdv(c) = dpdv[c][k];
      d.d2pdu2(c) = d2pdu2[c][k];
      d.d2pdudv(c) = d2pdudv[c][k];
      d.d2pdv2(c) = d2pdv2[c][k];
    }
    return d;
  }
};

/// Fills `d` for the N points (u[k], v[k]): through the surface's own block evaluation when it
/// has one, else one scalar derivatives() call per point.
template <class Surface, class S, int N>
void fill_derivatives(const Surface& surface, const S (&u)[N], const S (&v)[N],
                      DerivativeBlock<S, N>& d) {
  if constexpr (requires { surface.derivatives(u, v, d); }) {
    surface.derivatives(u, v, d);
  } else {
    for (int k = 0; k < N; ++k)
      d.set(k, surface.derivatives(u[k], v[k]));
  }
}

}  // namespace dgtex
