// Test support: Richardson-extrapolated central differences (the independent reference for
// every analytic derivative) and seeded random sampling.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "dgtex/math/conventions.hpp"

namespace dgtex::test {

/// The scalar types every formula is tested in.
using Scalars = ::testing::Types<float, double>;

/// Tolerances: double results are compared with FD references directly; float results are
/// compared with the same double references, so their tolerance is float rounding, not FD.
template <class S>
constexpr double tolerance(double for_double, double for_float) {
  return std::is_same_v<S, float> ? for_float : for_double;
}

/// d f(x0 + t e)/dt at t = 0 by central differences with one Richardson step:
/// D(h) = (f(h) − f(−h))/2h,  (4 D(h/2) − D(h))/3 has error O(h⁴).
template <class F>
auto derivative(const F& f, double h = 1e-3) {
  auto central = [&](double s) { return ((f(s) - f(-s)) / (2 * s)).eval(); };
  return ((4 * central(h / 2) - central(h)) / 3).eval();
}

/// d²f(x0 + t e)/dt² at t = 0: second central difference with one Richardson step.
template <class F>
auto second_derivative(const F& f, double h = 1e-3) {
  const auto f0 = f(0.0);
  auto central = [&](double s) { return ((f(s) - 2 * f0 + f(-s)) / (s * s)).eval(); };
  return ((4 * central(h / 2) - central(h)) / 3).eval();
}

/// ∂²f/∂a∂b of f(a, b) at (0, 0): the four-point mixed difference with one Richardson step.
template <class F>
auto mixed_derivative(const F& f, double h = 1e-3) {
  auto central = [&](double s) {
    return ((f(s, s) - f(s, -s) - f(-s, s) + f(-s, -s)) / (4 * s * s)).eval();
  };
  return ((4 * central(h / 2) - central(h)) / 3).eval();
}

/// A seeded generator per test, so failures reproduce. DGTEX_TEST_SEED=n in the environment
/// mixes n into every seed: a run over fresh cases, to find a tolerance that only held for the
/// usual draws (CI runs the default cases; a failure reproduces with the same n).
inline std::mt19937_64 rng(unsigned seed) {
  if (const char* extra = std::getenv("DGTEX_TEST_SEED"))
    seed ^= unsigned(std::strtoul(extra, nullptr, 10)) * 0x9E3779B9u;
  return std::mt19937_64(seed);
}

inline double uniform(std::mt19937_64& g, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(g);
}

// Several draws go through these (or through comma initialisation, `v << uniform(g, …), …`),
// never as the arguments of one call such as `Vec3<double>(uniform(g, …), uniform(g, …), …)`:
// a call's arguments are not sequenced — GCC evaluates them right to left, Clang left to right
// — so the release (GCC) and sanitize (Clang) builds would test different cases, and a failure
// in one would not reproduce in the other.

/// N draws from [lo, hi), in order, as a row vector.
template <int N>
Eigen::Matrix<double, 1, N> uniform_vector(std::mt19937_64& g, double lo, double hi) {
  Eigen::Matrix<double, 1, N> v;
  for (int k = 0; k < N; ++k)
    v(k) = uniform(g, lo, hi);
  return v;
}

/// A half-open interval [lo, hi) to draw from.
struct Range {
  double lo, hi;
};

/// One draw per coordinate, each from its own range, in order.
inline Vec2<double> uniform_box(std::mt19937_64& g, Range x, Range y) {
  const double a = uniform(g, x.lo, x.hi);
  return {a, uniform(g, y.lo, y.hi)};
}
inline Vec3<double> uniform_box(std::mt19937_64& g, Range x, Range y, Range z) {
  const double a = uniform(g, x.lo, x.hi), b = uniform(g, y.lo, y.hi);
  return {a, b, uniform(g, z.lo, z.hi)};
}

/// Relative error |a − b| / max(|b|, floor), the metric used throughout the tests.
template <class A, class B>
double relative_error(const A& a, const B& b, double floor = 1.0) {
  const auto diff = (a.template cast<double>() - b.template cast<double>()).eval();
  return diff.norm() / std::max(b.template cast<double>().norm(), floor);
}

}  // namespace dgtex::test
