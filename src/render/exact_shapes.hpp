// Private to the renderer: the analytic objects intersected in closed form in object space —
// plane, sphere, cylinder, cone, torus — and their surface derivatives at a hit, through the
// parametric surfaces' own uv_of() and derivatives() (geometry/parametric_surfaces.hpp).
#pragma once

#include <limits>

#include "dgtex/geometry/surface_derivatives.hpp"
#include "dgtex/render/scene.hpp"

namespace dgtex::render::detail {

/// The closest t in (t_min, t_max) where o + t·d (object space) meets the analytic object;
/// infinity where it does not (patches and meshes: always infinity, they go through Embree).
double intersect_exact(const ObjectDesc& obj, const Vec3<double>& o, const Vec3<double>& d,
                       double t_min, double t_max);

/// The derivatives at the object-space point x of an analytic object, in object space and the
/// surface's own (u, v), and the closed-form unit normal (which stands in where the
/// derivatives are degenerate: poles, the apex).
struct ExactPoint {
  SurfaceDerivatives<double> derivatives;
  Vec2<double> uv = Vec2<double>::Zero();
  Vec3<double> normal = Vec3<double>::UnitZ();
};
ExactPoint exact_point(const ObjectDesc& obj, const Vec3<double>& x);

/// A ball holding the whole analytic object in object space: a ray that misses it (or meets it
/// only outside its t interval) cannot hit the object, so the closed form need not run.
/// An unbounded plane has radius infinity.
struct BoundingBall {
  Vec3<double> centre = Vec3<double>::Zero();
  double radius = std::numeric_limits<double>::infinity();
};
BoundingBall object_bound(const ObjectDesc& obj);

}  // namespace dgtex::render::detail
