// The real roots of a polynomial inside an interval, by isolation through its derivatives: the
// roots of p′ (found the same way, down to a linear polynomial) cut [lo, hi] into pieces on
// which p is monotone, and each piece whose ends differ in sign holds exactly one root, found
// by Newton's method kept inside the bracket by bisection. No eigenvalues: for a ray against a
// torus (a quartic over a short interval) this is a few dozen evaluations of p, where a
// companion-matrix solver works a 4×4 Schur decomposition for every ray.
//
// A root where p touches zero without crossing (a double root: a grazing ray) is found only if
// p is exactly 0 there. Roots come out in increasing order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace dgtex {

/// p(t) for the coefficients c[0] + c[1] t + … + c[N] t^N (Horner).
template <class S, std::size_t M>
S polynomial_value(const std::array<S, M>& c, S t) {
  S v = c[M - 1];
  for (std::size_t k = M - 1; k-- > 0;)
    v = v * t + c[k];
  return v;
}

/// The real roots of c[0] + c[1] t + … + c[N] t^N in [lo, hi], written to `roots` in increasing
/// order; returns how many (at most N). c[N] may be 0 (a lower degree); the zero polynomial has
/// none.
template <class S, std::size_t M>
int polynomial_roots_in(const std::array<S, M>& c, S lo, S hi, S* roots) {
  static_assert(M >= 2, "a polynomial of degree ≥ 1");
  if (!(lo <= hi)) return 0;
  // The zero polynomial vanishes everywhere: no roots are reported (and none overflow `roots`).
  if (std::all_of(c.begin(), c.end(), [](S x) { return x == S(0); })) return 0;
  if constexpr (M == 2) {
    if (c[1] == 0) return 0;
    const S t = -c[0] / c[1];
    if (!(t >= lo && t <= hi)) return 0;
    roots[0] = t;
    return 1;
  } else {
    // The derivative's roots: where p may turn.
    std::array<S, M - 1> d;
    for (std::size_t k = 0; k + 1 < M; ++k)
      d[k] = S(k + 1) * c[k + 1];
    std::array<S, M + 1> cuts;
    cuts[0] = lo;
    const int nd = polynomial_roots_in(d, lo, hi, cuts.data() + 1);
    cuts[std::size_t(nd) + 1] = hi;
    int n = 0;
    S a = lo, pa = polynomial_value(c, lo);
    if (pa == 0) roots[n++] = lo;
    for (int i = 1; i <= nd + 1; ++i) {
      const S b = cuts[std::size_t(i)], pb = polynomial_value(c, b);
      if (pb == 0) {
        if (n == 0 || roots[n - 1] != b) roots[n++] = b;
      } else if (pa != 0 && (pa < 0) != (pb < 0)) {
        // One root in (a, b), p monotone: Newton from the midpoint, a bisection step whenever
        // it would leave the bracket or stall.
        S x0 = a, x1 = b;  // p(x0) has pa's sign
        S t = (a + b) / 2;
        for (int it = 0; it < 100; ++it) {
          const S pt = polynomial_value(c, t);
          if (pt == 0) break;
          ((pt < 0) == (pa < 0) ? x0 : x1) = t;
          S dp = 0;
          for (std::size_t k = M - 1; k-- > 0;)
            dp = dp * t + d[k];
          const S newton = t - pt / dp;
          const S lo_b = std::min(x0, x1), hi_b = std::max(x0, x1);
          const S next = newton > lo_b && newton < hi_b ? newton : (x0 + x1) / 2;
          if (next == t || hi_b - lo_b <= std::numeric_limits<S>::epsilon() * std::abs(t)) {
            t = next;
            break;
          }
          t = next;
        }
        roots[n++] = t;
      }
      a = b, pa = pb;
    }
    return n;
  }
}

}  // namespace dgtex
