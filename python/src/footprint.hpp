// The footprint module's batches, shared with the texture bindings (sample() takes them as J).
#pragma once

#include <vector>

#include "arrays.hpp"
#include "dgtex/footprint/pixel_footprints.hpp"
#include "dgtex/footprint/texture_jacobian.hpp"

namespace dgtex::python {

using Jacobians = Batch<TextureJacobian>;
using Footprints = Batch<PixelFootprint>;

/// J in precision S from a Jacobians or Footprints batch (statuses kept) or an (N, 2, 2) array
/// (a row with anything not finite: non_finite_input).
template <class S>
std::vector<TextureJacobian<S>> jacobians_of(py::handle j);

}  // namespace dgtex::python
