#include "exact_shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "dgtex/geometry/parametric_surfaces.hpp"
#include "dgtex/math/polynomial_roots.hpp"

namespace dgtex::render::detail {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// Roots of a t² + 2 b t + c = 0 in increasing order (the numerically stable pair).
bool quadratic(double a, double b, double c, double& t0, double& t1) {
  const double disc = b * b - a * c;
  if (!(disc >= 0) || !(a > 0)) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0) {
    t0 = t1 = -b / a;
    return true;
  }
  t0 = q / a;
  t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

/// The real roots of a t² + 2 b t + c = 0 for any sign of a (a cone's quadric), increasing;
/// a = 0 (the ray parallel to a generator) leaves the one root of 2 b t + c = 0.
int quadric_roots(double a, double b, double c, double& t0, double& t1) {
  if (a == 0) {
    if (b == 0) return 0;
    t0 = t1 = -c / (2 * b);
    return 1;
  }
  if (a < 0) a = -a, b = -b, c = -c;
  return quadratic(a, b, c, t0, t1) ? 2 : 0;
}

/// The ray's hits in (t_min, t_max) on the torus (|x|² + R² − r²)² = 4R²(x² + y²): the real
/// roots of the quartic f(o + t·d) on a ray shifted to its closest approach to the centre (small
/// coefficients), isolated in the interval (math/polynomial_roots.hpp), then polished by Newton
/// steps on f itself. Rays that miss the torus's slab |z| ≤ r or its bounding sphere inside the
/// interval are answered without the solver (most rays that come near a torus do: shadow rays, rays
/// over it). Returns how many roots were written to `roots`, in increasing order.
int torus_roots(const Vec3<double>& o0, const Vec3<double>& d, double big_r, double small_r,
                double t_min, double t_max, std::array<double, 4>& roots) {
  const double a = d.squaredNorm();
  const double t0 = -o0.dot(d) / a;
  const Vec3<double> o = o0 + t0 * d;
  // Where the ray is inside the bounding sphere and the slab (padded: the roots themselves
  // are polished to rounding, and culling must never drop one).
  const double bound = (big_r + small_r) * (1 + 1e-9), slab = small_r * (1 + 1e-9);
  const double reach2 = bound * bound - o.squaredNorm();
  if (!(reach2 >= 0)) return 0;
  const double reach = std::sqrt(reach2 / a);
  double lo = std::max(t_min - t0, -reach), hi = std::min(t_max - t0, reach);
  if (d(2) != 0) {
    const double z0 = (-slab - o(2)) / d(2), z1 = (slab - o(2)) / d(2);
    lo = std::max(lo, std::min(z0, z1));
    hi = std::min(hi, std::max(z0, z1));
  } else if (std::abs(o(2)) > slab) {
    return 0;
  }
  if (!(lo <= hi)) return 0;
  const double r2 = big_r * big_r, b = o.dot(d), c = o.squaredNorm() + r2 - small_r * small_r;
  const double pa = d.head<2>().squaredNorm(), pb = o.head<2>().dot(d.head<2>()),
               pc = o.head<2>().squaredNorm();
  const std::array<double, 5> poly = {// increasing powers of t
                                      c * c - 4 * r2 * pc, 4 * b * c - 8 * r2 * pb,
                                      4 * b * b + 2 * a * c - 4 * r2 * pa, 4 * a * b, a * a};
  const auto f = [&](double t, double& df) {
    const Vec3<double> x = o + t * d;
    const double s = x.squaredNorm() + r2 - small_r * small_r;
    df = (4 * s * x - 8 * r2 * Vec3<double>(x(0), x(1), 0)).dot(d);
    return s * s - 4 * r2 * x.head<2>().squaredNorm();
  };
  const int n = polynomial_roots_in(poly, lo, hi, roots.data());
  for (int r = 0; r < n; ++r) {
    double t = roots[std::size_t(r)];
    for (int k = 0; k < 3; ++k) {
      double df;
      const double v = f(t, df);
      if (!(df != 0)) break;
      const double step = v / df;
      if (!std::isfinite(step) || std::abs(step) > 1e-3 * (1 + std::abs(t))) break;
      t -= step;
    }
    roots[std::size_t(r)] = t0 + t;
  }
  for (int i = 1; i < n; ++i)  // at most four: insertion (std::sort trips GCC's bounds check)
    for (int j = i; j > 0 && roots[std::size_t(j)] < roots[std::size_t(j - 1)]; --j)
      std::swap(roots[std::size_t(j)], roots[std::size_t(j - 1)]);
  return n;
}

}  // namespace

double intersect_exact(const ObjectDesc& obj, const Vec3<double>& o, const Vec3<double>& d,
                       double t_min, double t_max) {
  double t = inf;
  const auto accept = [&](double c) {
    if (c > t_min && c < t_max && c < t) t = c;
  };
  switch (obj.kind) {
    case ObjectDesc::Kind::plane: {
      if (d(2) == 0) return inf;
      const double c = -o(2) / d(2);
      const Vec3<double> x = o + c * d;
      if ((obj.size(0) == 0 || std::abs(x(0)) <= obj.size(0) / 2) &&
          (obj.size(1) == 0 || std::abs(x(1)) <= obj.size(1) / 2))
        accept(c);
      break;
    }
    case ObjectDesc::Kind::sphere: {
      double t0, t1;
      if (!quadratic(d.squaredNorm(), o.dot(d), o.squaredNorm() - obj.radius * obj.radius, t0, t1))
        return inf;
      accept(t1);
      accept(t0);
      break;
    }
    case ObjectDesc::Kind::cylinder: {
      double t0, t1;
      const double r2 = obj.radius * obj.radius;
      if (!quadratic(d.head<2>().squaredNorm(), o.head<2>().dot(d.head<2>()),
                     o.head<2>().squaredNorm() - r2, t0, t1))
        return inf;
      for (const double c : {t1, t0})
        if (std::abs(o(2) + c * d(2)) <= obj.height / 2) accept(c);
      break;
    }
    case ObjectDesc::Kind::cone: {
      // x² + y² = (k (h − z))², k = r/h, for 0 ≤ z ≤ h (the base circle at z = 0, open).
      const double k2 = obj.radius * obj.radius / (obj.height * obj.height), hz = obj.height - o(2);
      double t0, t1;
      const int n = quadric_roots(d.head<2>().squaredNorm() - k2 * d(2) * d(2),
                                  o.head<2>().dot(d.head<2>()) + k2 * hz * d(2),
                                  o.head<2>().squaredNorm() - k2 * hz * hz, t0, t1);
      for (int r = 0; r < n; ++r) {
        const double c = r == 0 ? t0 : t1, z = o(2) + c * d(2);
        if (z >= 0 && z <= obj.height) accept(c);
      }
      break;
    }
    case ObjectDesc::Kind::torus: {
      std::array<double, 4> roots;
      const int n = torus_roots(o, d, obj.radius, obj.minor_radius, t_min, t_max, roots);
      for (int r = 0; r < n; ++r)
        accept(roots[std::size_t(r)]);
      break;
    }
    case ObjectDesc::Kind::bilinear_patch:
    case ObjectDesc::Kind::bezier_patch:
    case ObjectDesc::Kind::mesh:
      return inf;  // through Embree (patches: then refined exactly)
  }
  return t;
}

ExactPoint exact_point(const ObjectDesc& obj, const Vec3<double>& x) {
  ExactPoint p;
  switch (obj.kind) {
    case ObjectDesc::Kind::plane: {
      const Plane<double> plane;  // z = 0, (u, v) = (x, y)
      p.uv = plane.uv_of(x);
      p.derivatives = plane.derivatives(p.uv(0), p.uv(1));
      break;
    }
    case ObjectDesc::Kind::sphere: {
      const Sphere<double> sphere{obj.radius};
      p.uv = sphere.uv_of(x);
      p.derivatives = sphere.derivatives(p.uv(0), p.uv(1));
      p.normal = x / obj.radius;
      break;
    }
    case ObjectDesc::Kind::cylinder: {
      // Centred on the origin: the Cylinder's z ∈ [0, h] shifted down by h/2.
      const Cylinder<double> cylinder{obj.radius, obj.height};
      p.uv = cylinder.uv_of(x + Vec3<double>(0, 0, obj.height / 2));
      p.derivatives = cylinder.derivatives(p.uv(0), p.uv(1));
      p.derivatives.position(2) -= obj.height / 2;
      p.normal = Vec3<double>(x(0), x(1), 0) / obj.radius;
      break;
    }
    case ObjectDesc::Kind::torus: {
      const Torus<double> torus{obj.radius, obj.minor_radius};
      p.uv = torus.uv_of(x);
      p.derivatives = torus.derivatives(p.uv(0), p.uv(1));
      const double rho = std::hypot(x(0), x(1));
      const Vec3<double> ring(obj.radius * x(0) / rho, obj.radius * x(1) / rho, 0);
      p.normal = (x - ring).normalized();
      break;
    }
    case ObjectDesc::Kind::cone: {
      const Cone<double> cone{obj.radius, obj.height};
      p.uv = cone.uv_of(x);
      p.derivatives = cone.derivatives(p.uv(0), p.uv(1));
      const double rho = std::hypot(x(0), x(1));  // the apex has no normal: +z stands in
      if (rho > 0)
        p.normal = Vec3<double>(x(0) / rho, x(1) / rho, obj.radius / obj.height).normalized();
      break;
    }
    case ObjectDesc::Kind::bilinear_patch:
    case ObjectDesc::Kind::bezier_patch:
    case ObjectDesc::Kind::mesh:
      break;  // not analytic
  }
  return p;
}

BoundingBall object_bound(const ObjectDesc& obj) {
  BoundingBall b;
  switch (obj.kind) {
    case ObjectDesc::Kind::plane:
      if (obj.size(0) > 0 && obj.size(1) > 0) b.radius = obj.size.norm() / 2;
      break;
    case ObjectDesc::Kind::sphere:
      b.radius = obj.radius;
      break;
    case ObjectDesc::Kind::cylinder:
      b.radius = std::hypot(obj.radius, obj.height / 2);
      break;
    case ObjectDesc::Kind::cone:
      b.centre = Vec3<double>(0, 0, obj.height / 2);
      b.radius = std::hypot(obj.radius, obj.height / 2);
      break;
    case ObjectDesc::Kind::torus:
      b.radius = obj.radius + obj.minor_radius;
      break;
    case ObjectDesc::Kind::bilinear_patch:
    case ObjectDesc::Kind::bezier_patch:
    case ObjectDesc::Kind::mesh:
      break;  // not analytic: unbounded here (Embree bounds them)
  }
  return b;
}

}  // namespace dgtex::render::detail
