// User parametric surfaces: write only the position p(u,v); the first and second derivatives
// are computed exactly (to rounding) by nested forward-mode automatic differentiation with
// Eigen's AutoDiffScalar (the outer level differentiates the inner level's value and
// gradient, giving the Hessian).
//
//   auto saddle = dgtex::make_surface([](auto u, auto v) {
//     using T = decltype(u);
//     using std::sin;                        // ADL finds Eigen's overloads for AutoDiff
//     return dgtex::Vec3<T>(u, v, sin(u) * v);
//   });
//   dgtex::Neighborhood<double> nb = dgtex::neighborhood(saddle, 0.3, 0.4);
//
// The callable is invoked with T = a nested AutoDiffScalar; it must be generic in T and
// return Vec3<T>. Give intermediates the type T, not `auto`: AutoDiff expressions refer to
// temporaries and must not outlive the statement. Write constants as T(0.3) (not 0.3) so the
// same callable also works in float, where AutoDiff does not mix double and float.
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first
#include <utility>

#include "dgtex/geometry/surface_derivatives.hpp"

namespace dgtex {

/// The second-order forward-mode scalar used to evaluate user surfaces over (u,v).
template <class S>
using AutoDiff1 = Eigen::AutoDiffScalar<Eigen::Matrix<S, 2, 1>>;
template <class S>
using AutoDiff2 = Eigen::AutoDiffScalar<Eigen::Matrix<AutoDiff1<S>, 2, 1>>;

/// Seeds variable `index` (0 = u, 1 = v) of a 2-variable, second-order AutoDiff scalar.
template <class S>
AutoDiff2<S> autodiff_variable(S value, int index) {
  using Inner = AutoDiff1<S>;
  const Eigen::Matrix<S, 2, 1> zero = Eigen::Matrix<S, 2, 1>::Zero();
  AutoDiff2<S> x;
  x.value() = Inner(value, 2, index);
  x.derivatives() << Inner(S(index == 0), zero), Inner(S(index == 1), zero);
  return x;
}

/// SurfaceDerivatives of any generic callable p(u,v) by nested AutoDiff.
template <class S, class F>
SurfaceDerivatives<S> autodiff_derivatives(const F& p, S u, S v) {
  static_assert(
      std::is_same_v<std::decay_t<std::invoke_result_t<const F&, AutoDiff2<S>, AutoDiff2<S>>>,
                     Vec3<AutoDiff2<S>>>,
      "a surface callable must return Vec3<T> (a plain vector, not an Eigen expression)");
  const Vec3<AutoDiff2<S>> q = p(autodiff_variable(u, 0), autodiff_variable(v, 1));
  SurfaceDerivatives<S> d;
  for (int k = 0; k < 3; ++k) {
    const auto& c = q(k);
    d.position(k) = c.value().value();
    // A coordinate that does not depend on (u,v) carries empty derivative vectors.
    if (c.value().derivatives().size() == 2) {
      d.dpdu(k) = c.value().derivatives()(0);
      d.dpdv(k) = c.value().derivatives()(1);
    }
    if (c.derivatives().size() == 2) {
      const auto& du = c.derivatives()(0).derivatives();
      const auto& dv = c.derivatives()(1).derivatives();
      if (du.size() == 2) d.d2pdu2(k) = du(0), d.d2pdudv(k) = du(1);
      if (dv.size() == 2) d.d2pdv2(k) = dv(1);
    }
  }
  return d;
}

/// A parametric surface given only by its position callable.
template <class F>
struct UserSurface {
  F p;

  template <class T>
  auto position(const T& u, const T& v) const {
    return p(u, v);
  }
  template <class S>
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    return autodiff_derivatives(p, u, v);
  }
};

template <class F>
UserSurface<F> make_surface(F p) {
  return UserSurface<F>{std::move(p)};
}

}  // namespace dgtex
