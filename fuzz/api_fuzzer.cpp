// libFuzzer target for the library's public functions (issue #26: "valid ⇒ finite"): fuzzed
// numbers — ordinary, huge, tiny, zero, ±inf and NaN — through cameras, projection, camera ray
// differentials, advancing, the functional maps, the facing interface, reflection and
// refraction of ray differentials, J at a hit and footprints, in float and double. Whatever a
// result's status, a result marked valid must be finite throughout; never a crash or a
// sanitizer report.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"
#include "dgtex/footprint/footprint.hpp"
#include "dgtex/footprint/ray_jacobian.hpp"
#include "dgtex/mapping/functional_maps.hpp"
#include "dgtex/wavefront/interface.hpp"
#include "dgtex/wavefront/ray_differential_tracing.hpp"

namespace {

using namespace dgtex;

template <class S>
S number(FuzzedDataProvider& f) {
  switch (f.ConsumeIntegralInRange(0, 9)) {
    case 0:
      return std::numeric_limits<S>::quiet_NaN();
    case 1:
      return f.ConsumeBool() ? std::numeric_limits<S>::infinity()
                             : -std::numeric_limits<S>::infinity();
    case 2:
      return (f.ConsumeBool() ? 1 : -1) * std::numeric_limits<S>::max();
    case 3:
      return (f.ConsumeBool() ? 1 : -1) * std::numeric_limits<S>::denorm_min();
    case 4:
      return S(0);
    case 5:
      return S(f.ConsumeFloatingPoint<double>());  // any magnitude
    default:
      return S(f.ConsumeFloatingPointInRange<double>(-10, 10));  // the ordinary range
  }
}

template <class M, class S>
M matrix(FuzzedDataProvider& f) {
  M m;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c)
      m(r, c) = number<S>(f);
  return m;
}

/// Aborts, naming the result, where one marked valid is not finite.
void require(bool finite_if_valid, const char* what) {
  if (finite_if_valid) return;
  std::fprintf(stderr, "api_fuzzer: %s is valid but not finite\n", what);
  std::abort();
}

template <class S>
void check_ray(const RayDifferentials<S>& r, const char* what) {
  require(!r.valid() || (r.origin.allFinite() && r.direction.allFinite() &&
                         r.dorigin_dij.allFinite() && r.ddirection_dij.allFinite()),
          what);
}

template <class S>
void run(FuzzedDataProvider& f) {
  using V3 = Vec3<S>;
  // A camera, a point projected, a ray through a pixel and onward.
  const V3 eye = matrix<V3, S>(f), target = matrix<V3, S>(f), up = matrix<V3, S>(f);
  const S fov = number<S>(f), near = number<S>(f), far = number<S>(f);
  const int w = f.ConsumeIntegralInRange(-2, 4096), h = f.ConsumeIntegralInRange(-2, 4096);
  if (const auto cam = look_at_perspective<S>(eye, target, up, fov, w, h, near, far)) {
    const ScreenPoint<S> p = project(*cam, matrix<V3, S>(f));
    require(!p.valid() || (p.ij.allFinite() && std::isfinite(p.k) && std::isfinite(p.w)),
            "project");
    const RayDifferentials<S> r = camera_ray_differentials(*cam, matrix<Vec2<S>, S>(f));
    check_ray(r, "camera_ray_differentials");
    check_ray(advance(r, number<S>(f)), "advance");
  }
  // The functional maps.
  const V3 x = matrix<V3, S>(f);
  for (const MapSample<S>& m : {planar_map(x), cylindrical_map(x), spherical_map(x), cube_map(x)})
    require(!m.valid() || (m.uv.allFinite() && m.duv_dxyz.allFinite()), "a functional map");
  // A ray meeting an interface: reflected, refracted, and J at the hit.
  RayDifferentials<S> ray;
  ray.origin = matrix<V3, S>(f);
  ray.direction = matrix<V3, S>(f);
  if (f.ConsumeBool() && ray.direction.norm() > 0) ray.direction.normalize();
  ray.dorigin_dij = matrix<Mat23<S>, S>(f);
  ray.ddirection_dij = matrix<Mat23<S>, S>(f);
  V3 n = matrix<V3, S>(f);
  if (f.ConsumeBool() && n.norm() > 0) n.normalize();
  const Interface<S> s =
      facing_interface(matrix<V3, S>(f), n, matrix<Mat3<S>, S>(f), ray.direction);
  require(!s.valid() || (s.position.allFinite() && s.normal.allFinite() && s.dndx.allFinite()),
          "facing_interface");
  if (s.valid()) {
    check_ray(reflect(ray, s), "reflect");
    check_ray(refract(ray, s, number<S>(f), number<S>(f)), "refract");
  }
  const TextureJacobian<S> j = jacobian_at_hit(ray, matrix<V3, S>(f), n, matrix<Mat23<S>, S>(f));
  require(!j.valid() || j.duv_dij.allFinite(), "jacobian_at_hit");
  // Footprints of that J and of an arbitrary one.
  TextureJacobian<S> any;
  any.duv_dij = matrix<Mat2<S>, S>(f);
  any.status = f.ConsumeBool() ? Status::ok : Status::no_derivatives;
  for (const TextureJacobian<S>& jj : {j, any}) {
    const Footprint<S> fp = make_footprint(jj);
    if (!fp.valid()) continue;
    const Ellipse<S> e = fp.ellipse();
    require(fp.duv_dij.allFinite() && fp.parallelogram().allFinite() &&
                fp.rectangle().allFinite() && std::isfinite(e.major_diameter) &&
                std::isfinite(e.minor_diameter) && e.major_axis.allFinite() &&
                e.minor_axis.allFinite(),
            "make_footprint");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider f(data, size);
  if (f.ConsumeBool())
    run<float>(f);
  else
    run<double>(f);
  return 0;
}
