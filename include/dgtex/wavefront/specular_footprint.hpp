// Anti-aliased specular footprints (seed §12.1, completed in formulas.md): a pixel's camera ray
// differentials carried through N specular events — mirror reflections, refractions into and
// out of glass — to the textured surface, where the §8 slide gives J = ∂(u,v)/∂(i,j). The
// caller (a renderer) finds each hit along the current ray; this is the differential part only.
#pragma once

#include <span>

#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"

namespace dgtex {

template <class S>
struct SpecularEvent {
  enum class Kind { reflection, refraction };
  Neighborhood<S> hit;  ///< the surface at the point where the current ray meets it
  Kind kind = Kind::reflection;
  S eta_i = S(1);  ///< refraction: index on the incoming side
  S eta_t = S(1);  ///< refraction: index on the far side
};

/// The ray differentials after all `events` (each hit must lie on the then-current ray), then
/// J on `target` by the §8 slide. The status says where and why it failed (a missed event,
/// total internal reflection, edge-on, a degenerate target).
template <class S>
TextureJacobian<S> specular_footprint(const RayDifferentials<S>& camera_ray,
                                      std::span<const SpecularEvent<S>> events,
                                      const Neighborhood<S>& target);

/// The same propagation, returning the ray differentials leaving the last event.
template <class S>
RayDifferentials<S> trace_specular(const RayDifferentials<S>& camera_ray,
                                   std::span<const SpecularEvent<S>> events);

}  // namespace dgtex
