// Test support: checks a surface's SurfaceDerivatives<S> against Richardson central
// differences of its double-precision position (the independent reference).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "dgtex/geometry/surface_derivatives.hpp"
#include "support/finite_differences.hpp"

namespace dgtex::test {

/// The FD reference of every derivative at (u, v), from `position` alone.
template <class PositionFn>
SurfaceDerivatives<double> fd_derivatives(const PositionFn& position, double u, double v) {
  SurfaceDerivatives<double> d;
  d.position = position(u, v);
  d.dpdu = derivative([&](double t) { return position(u + t, v); });
  d.dpdv = derivative([&](double t) { return position(u, v + t); });
  d.d2pdu2 = second_derivative([&](double t) { return position(u + t, v); });
  d.d2pdv2 = second_derivative([&](double t) { return position(u, v + t); });
  d.d2pdudv = mixed_derivative([&](double a, double b) { return position(u + a, v + b); });
  return d;
}

/// Largest relative deviation of `got` from `ref` over the six fields, each relative to the
/// point's scale (the largest reference vector), so that a zero field is not divided by 0.
template <class S>
double max_relative_deviation(const SurfaceDerivatives<S>& got,
                              const SurfaceDerivatives<double>& ref) {
  const Vec3<double>* r[] = {&ref.position, &ref.dpdu,    &ref.dpdv,
                             &ref.d2pdu2,   &ref.d2pdudv, &ref.d2pdv2};
  const Vec3<S>* g[] = {&got.position, &got.dpdu,    &got.dpdv,
                        &got.d2pdu2,   &got.d2pdudv, &got.d2pdv2};
  double scale = 0, err = 0;
  for (const auto* x : r)
    scale = std::max(scale, x->norm());
  for (int k = 0; k < 6; ++k)
    err = std::max(err, (g[k]->template cast<double>() - *r[k]).norm());
  return err / scale;
}

/// ≥ 10³ seeded (u,v) in [0,1] × [v_lo, v_hi]: analytic derivatives in S against FD in double.
template <class S, class SurfaceS, class SurfaceD>
void expect_derivatives_match_fd(const SurfaceS& surface, const SurfaceD& reference,
                                 double tolerance, double v_lo = 0.0, double v_hi = 1.0,
                                 int cases = 1000, unsigned seed = 1) {
  auto g = rng(seed);
  double worst = 0;
  auto position = [&](double u, double v) { return reference.position(u, v); };
  for (int i = 0; i < cases; ++i) {
    const double u = uniform(g, 0, 1), v = uniform(g, v_lo, v_hi);
    const SurfaceDerivatives<S> got = surface.derivatives(S(u), S(v));
    const double e =
        max_relative_deviation(got, fd_derivatives(position, double(S(u)), double(S(v))));
    worst = std::max(worst, e);
    ASSERT_LE(e, tolerance) << "at u=" << u << " v=" << v;
  }
  ::testing::Test::RecordProperty("max_relative_error", std::to_string(worst));
}

}  // namespace dgtex::test
