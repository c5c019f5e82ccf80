// The lane kernels' view of their input derivatives (internal): component c of point k, from
// a DerivativeBlock (by component) or from one SurfaceDerivatives read in place. The one-point
// calls use the second: copying a SurfaceDerivatives the surface has just stored float by
// float into a one-point block goes by 8-byte moves, and the failed store forwarding cost the
// one-point calls much of their time.
#pragma once

#include "dgtex/geometry/surface_derivatives.hpp"

namespace dgtex::detail {

template <class S, int N>
struct BlockInput {
  const DerivativeBlock<S, N>& d;
  S position(int c, int k) const { return d.position[c][k]; }
  S dpdu(int c, int k) const { return d.dpdu[c][k]; }
  S dpdv(int c, int k) const { return d.dpdv[c][k]; }
  S d2pdu2(int c, int k) const { return d.d2pdu2[c][k]; }
  S d2pdudv(int c, int k) const { return d.d2pdudv[c][k]; }
  S d2pdv2(int c, int k) const { return d.d2pdv2[c][k]; }
  SurfaceDerivatives<S> get(int k) const { return d.get(k); }
};

template <class S>
struct PointInput {
  const SurfaceDerivatives<S>& d;
  S position(int c, int) const { return d.position(c); }
  S dpdu(int c, int) const { return d.dpdu(c); }
  S dpdv(int c, int) const { return d.dpdv(c); }
  S d2pdu2(int c, int) const { return d.d2pdu2(c); }
  S d2pdudv(int c, int) const { return d.d2pdudv(c); }
  S d2pdv2(int c, int) const { return d.d2pdv2(c); }
  const SurfaceDerivatives<S>& get(int) const { return d; }
};

}  // namespace dgtex::detail
