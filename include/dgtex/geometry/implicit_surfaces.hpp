// Implicit surfaces f(x,y,z) = 0 (seed §1.2, §1.9): built-ins with analytic gradient and
// Hessian, user callables differentiated by nested AutoDiff, and the neighbourhood of the
// level set through a point.
//
// The neighbourhood of an implicit surface has no global (u,v). dgtex uses the local Monge
// patch over an orthonormal tangent frame (e1, e2) with e1 × e2 = n: tangents T = [e1; e2],
// G = I, uv = (0,0) at the point, Hessian rows x_ab = D_ab n, and D = −E H_f Eᵀ / |∇f|
// (§1.9 in row form). Normals are n = ∇f/|∇f|: outward for the built-ins (f < 0 inside).
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first
#include <utility>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/math/conventions.hpp"

namespace dgtex {

/// Value, gradient g = ∇f (1×3) and symmetric Hessian H_f (3×3) of f at a point.
template <class S>
struct ImplicitDerivatives {
  Vec3<S> position = Vec3<S>::Zero();
  S value = S(0);
  Vec3<S> gradient = Vec3<S>::Zero();
  Mat3<S> hessian = Mat3<S>::Zero();
};

/// f = |x|² − R².
template <class S>
struct ImplicitSphere {
  S radius = S(1);

  template <class T>
  T value(const Vec3<T>& x) const {
    return x(0) * x(0) + x(1) * x(1) + x(2) * x(2) - radius * radius;
  }
  ImplicitDerivatives<S> derivatives(const Vec3<S>& x) const {
    return {x, x.squaredNorm() - radius * radius, S(2) * x, S(2) * Mat3<S>::Identity()};
  }
};

/// f = x²/a² + y²/b² + z²/c² − 1, semi-axes (a, b, c).
template <class S>
struct ImplicitEllipsoid {
  Vec3<S> semi_axes = Vec3<S>(3, 2, 1);

  template <class T>
  T value(const Vec3<T>& x) const {
    T f = T(-1);
    for (int k = 0; k < 3; ++k)
      f += x(k) * x(k) / (semi_axes(k) * semi_axes(k));
    return f;
  }
  ImplicitDerivatives<S> derivatives(const Vec3<S>& x) const {
    const Vec3<S> inv2 = semi_axes.cwiseProduct(semi_axes).cwiseInverse();
    ImplicitDerivatives<S> d;
    d.position = x;
    d.value = x.cwiseProduct(x).dot(inv2) - S(1);
    d.gradient = S(2) * x.cwiseProduct(inv2);
    d.hessian = (S(2) * inv2).asDiagonal();
    return d;
  }
};

/// Torus about the z axis as the quartic f = (|x|² + R² − r²)² − 4R²(x² + y²), which, unlike
/// (√(x²+y²) − R)² + z² − r², is smooth everywhere (also on the z axis).
template <class S>
struct ImplicitTorus {
  S major_radius = S(3);
  S minor_radius = S(1);

  template <class T>
  T value(const Vec3<T>& x) const {
    const S r2 = major_radius * major_radius;
    const T s = x(0) * x(0) + x(1) * x(1) + x(2) * x(2) + (r2 - minor_radius * minor_radius);
    return s * s - S(4) * r2 * (x(0) * x(0) + x(1) * x(1));
  }
  ImplicitDerivatives<S> derivatives(const Vec3<S>& x) const {
    const S r2 = major_radius * major_radius;
    const S s = x.squaredNorm() + r2 - minor_radius * minor_radius;
    const Vec3<S> planar(x(0), x(1), S(0));
    ImplicitDerivatives<S> d;
    d.position = x;
    d.value = s * s - S(4) * r2 * planar.squaredNorm();
    d.gradient = S(4) * s * x - S(8) * r2 * planar;
    d.hessian = S(4) * s * Mat3<S>::Identity() + S(8) * x.transpose() * x;
    d.hessian(0, 0) -= S(8) * r2;
    d.hessian(1, 1) -= S(8) * r2;
    return d;
  }
};

/// Value, gradient and Hessian of any generic callable f(Vec3<T>) → T by nested AutoDiff.
/// The callable must return T, e.g. `return T(x(0) * x(0) - T(1));`: returning the bare
/// expression would dangle (refused at compile time).
template <class S, class F>
ImplicitDerivatives<S> autodiff_implicit_derivatives(const F& f, const Vec3<S>& x) {
  using Inner = Eigen::AutoDiffScalar<Eigen::Matrix<S, 3, 1>>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, 3, 1>>;
  const Eigen::Matrix<S, 3, 1> zero = Eigen::Matrix<S, 3, 1>::Zero();
  Vec3<Outer> xa;
  for (int k = 0; k < 3; ++k) {
    xa(k).value() = Inner(x(k), 3, k);
    xa(k).derivatives() << Inner(S(k == 0), zero), Inner(S(k == 1), zero), Inner(S(k == 2), zero);
  }
  // A callable returning an AutoDiff *expression* would hand back references to its own
  // destroyed temporaries; insist on the plain scalar so that mistake cannot compile.
  static_assert(
      std::is_same_v<std::decay_t<std::invoke_result_t<const F&, const Vec3<Outer>&>>, Outer>,
      "an implicit callable must return T itself (`return T(expr);`), not an "
      "AutoDiff expression");
  const Outer y = f(xa);
  ImplicitDerivatives<S> d;
  d.position = x;
  d.value = y.value().value();
  if (y.value().derivatives().size() == 3) d.gradient = y.value().derivatives().transpose();
  if (y.derivatives().size() == 3)
    for (int a = 0; a < 3; ++a)
      if (y.derivatives()(a).derivatives().size() == 3)
        d.hessian.row(a) = y.derivatives()(a).derivatives().transpose();
  return d;
}

/// An implicit surface given only by its value callable f(Vec3<T>) → T.
template <class F>
struct UserImplicit {
  F f;

  template <class T>
  T value(const Vec3<T>& x) const {
    return f(x);
  }
  template <class S>
  ImplicitDerivatives<S> derivatives(const Vec3<S>& x) const {
    return autodiff_implicit_derivatives(f, x);
  }
};

template <class F>
UserImplicit<F> make_implicit(F f) {
  return UserImplicit<F>{std::move(f)};
}

/// The neighbourhood of the level set of f through d.position (see the header comment).
/// Invalid when an input is not finite or ∇f vanishes (zero_gradient).
template <class S>
Neighborhood<S> neighborhood_from_implicit(const ImplicitDerivatives<S>& d);

/// Any implicit surface type with `ImplicitDerivatives<S> derivatives(const Vec3<S>&) const`.
template <class Implicit, class S>
Neighborhood<S> implicit_neighborhood(const Implicit& surface, const Vec3<S>& x) {
  return neighborhood_from_implicit(surface.derivatives(x));
}

/// §1.9: the change of the unit normal for a displacement dx (any dx, tangent or not):
/// dn = dg ((g·g) I − gᵀg) / (g·g)^{3/2}, dg = dx H_f.
template <class S>
Vec3<S> implicit_normal_differential(const ImplicitDerivatives<S>& d, const Vec3<S>& dx);

/// §1.9: the normal curvature κ_n = −dx·dn / dx·dx along a direction. The direction is first
/// projected into the tangent plane (only then is κ a normal curvature); NaN-free: a
/// direction along n returns 0 (and `ok` false).
template <class S>
S implicit_normal_curvature(const ImplicitDerivatives<S>& d, const Vec3<S>& direction,
                            bool* ok = nullptr);

}  // namespace dgtex
