// The footprint module's batches, shared with the texture bindings (sample() takes them as J).
#pragma once

#include <cmath>
#include <vector>

#include "arrays.hpp"
#include "dgtex/footprint/pixel_footprints.hpp"
#include "dgtex/footprint/texture_jacobian.hpp"

namespace dgtex::python {

using Jacobians = Batch<TextureJacobian>;
using Footprints = Batch<PixelFootprint>;

/// One row of an (N, 2, 2) J array (C order: J's rows ∂(u,v)/∂i, ∂(u,v)/∂j) as the library's
/// Jacobian: ok when all four entries are finite, else non_finite_input with J zero. The one
/// rule for J given as numbers, for footprints() and Texture.sample alike.
template <class S>
TextureJacobian<S> jacobian_from_row(const S* m) {
  TextureJacobian<S> j;
  const bool finite =
      std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]) && std::isfinite(m[3]);
  j.status = finite ? Status::ok : Status::non_finite_input;
  if (finite) j.duv_dij << m[0], m[1], m[2], m[3];
  return j;
}

/// J in precision S from a Jacobians or Footprints batch (statuses kept) or an (N, 2, 2) array
/// (a row with anything not finite: non_finite_input).
template <class S>
std::vector<TextureJacobian<S>> jacobians_of(py::handle j);

}  // namespace dgtex::python
