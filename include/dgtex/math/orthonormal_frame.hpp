// A right-handed orthonormal frame (e1, e2, n) for a unit normal n, continuous except where n_z
// changes sign (Duff et al. 2017, "Building an orthonormal basis, revisited"). Used for the
// implicit surfaces' Monge frame and the mesh vertices' tangent frames.
#pragma once

#include <cmath>

#include "dgtex/math/conventions.hpp"

namespace dgtex {

template <class S>
void orthonormal_frame(const Vec3<S>& n, Vec3<S>& e1, Vec3<S>& e2) {
  const S sign = std::copysign(S(1), n(2));
  const S a = S(-1) / (sign + n(2));
  const S b = n(0) * n(1) * a;
  e1 = Vec3<S>(S(1) + sign * n(0) * n(0) * a, sign * b, -sign * n(0));
  e2 = Vec3<S>(b, sign + n(1) * n(1) * a, -n(1));
}

}  // namespace dgtex
