// Shared by the texture tests: a valid Jacobian from its four entries.
#pragma once

#include "dgtex/footprint/texture_jacobian.hpp"

namespace dgtex::test {

/// J = [[a, b], [c, d]] = ∂(u,v)/∂(i,j), status ok.
inline TextureJacobian<float> jacobian(float a, float b, float c, float d) {
  TextureJacobian<float> j;
  j.duv_dij << a, b, c, d;
  j.status = Status::ok;
  return j;
}

}  // namespace dgtex::test
