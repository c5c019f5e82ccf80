// The local Taylor data of a parametric surface p(u,v) at one (u,v): position, the tangents
// x_u, x_v (§1.4) and the three distinct rows of the Hessian x_uu, x_uv, x_vv (§1.5).
// Every surface — built-in analytic, autodiff user surface, mesh — reduces to this before the
// Neighborhood is computed from it, so the geometry is written once.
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
};

}  // namespace dgtex
