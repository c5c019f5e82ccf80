#include "exact_shapes.hpp"

#include <unsupported/Eigen/Polynomials>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dgtex/geometry/parametric_surfaces.hpp"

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

/// The ray's hits on the torus (|x|² + R² − r²)² = 4R²(x² + y²): the real roots of the quartic
/// f(o + t·d), found by Eigen's companion-matrix solver on a ray shifted to its closest
/// approach to the centre (small coefficients), then polished by Newton steps on f itself.
/// Roots in increasing order.
std::vector<double> torus_roots(const Vec3<double>& o0, const Vec3<double>& d, double big_r,
                                double small_r) {
  const double a = d.squaredNorm();
  const double t0 = -o0.dot(d) / a;
  const Vec3<double> o = o0 + t0 * d;
  // Outside the bounding sphere's reach: no roots (and no work).
  const double bound = big_r + small_r;
  if (o.squaredNorm() > bound * bound * (1 + 1e-12)) return {};
  const double r2 = big_r * big_r, b = o.dot(d), c = o.squaredNorm() + r2 - small_r * small_r;
  const double pa = d.head<2>().squaredNorm(), pb = o.head<2>().dot(d.head<2>()),
               pc = o.head<2>().squaredNorm();
  Eigen::Matrix<double, 5, 1> poly;  // increasing powers of t
  poly << c * c - 4 * r2 * pc, 4 * b * c - 8 * r2 * pb, 4 * b * b + 2 * a * c - 4 * r2 * pa,
      4 * a * b, a * a;
  Eigen::PolynomialSolver<double, 4> solver(poly);
  std::vector<double> roots;
  const auto f = [&](double t, double& df) {
    const Vec3<double> x = o + t * d;
    const double s = x.squaredNorm() + r2 - small_r * small_r;
    df = (4 * s * x - 8 * r2 * Vec3<double>(x(0), x(1), 0)).dot(d);
    return s * s - 4 * r2 * x.head<2>().squaredNorm();
  };
  for (const auto& z : solver.roots()) {
    if (std::abs(z.imag()) > 1e-6 * (1 + std::abs(z.real()))) continue;
    double t = z.real();
    for (int k = 0; k < 3; ++k) {
      double df;
      const double v = f(t, df);
      if (!(df != 0)) break;
      const double step = v / df;
      if (!std::isfinite(step) || std::abs(step) > 1e-3 * (1 + std::abs(t))) break;
      t -= step;
    }
    roots.push_back(t0 + t);
  }
  std::sort(roots.begin(), roots.end());
  return roots;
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
    case ObjectDesc::Kind::torus:
      for (const double c : torus_roots(o, d, obj.radius, obj.minor_radius))
        accept(c);
      break;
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

}  // namespace dgtex::render::detail
