// Private timing hooks for bench/python/bench_bindings.py: the same C++ batched calls the
// bindings make, timed inside the extension (no Python in the loop), so the binding's overhead
// can be measured in one process. Not part of the API (underscored, not in the stub). The
// texture's twin is Texture._time_sample (texture.cpp).
#include <algorithm>
#include <chrono>

#include "bindings.hpp"

namespace dgtex::python {

namespace {

template <class F>
double best_seconds(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

template <class S>
double time_from_derivatives(const std::array<py::handle, 6>& d, int repeats) {
  std::array<Array<S>, 6> a;
  std::array<std::vector<Vec3<S>>, 6> storage;
  std::array<std::span<const Vec3<S>>, 6> s;
  for (int k = 0; k < 6; ++k) {
    a[k] = input<S>(d[k], "derivatives", {3});
    s[k] = rows<Vec3<S>>(a[k], storage[k]);
  }
  py::gil_scoped_release unlocked;
  return best_seconds(repeats, [&] {
    // As a C++ caller would: allocate the output, then the one batched call.
    std::vector<Neighborhood<S>> out(s[0].size());
    neighborhoods_from_derivatives(DerivativeArrays<S>{s[0], s[1], s[2], s[3], s[4], s[5]},
                                   std::span<const Vec2<S>>(), std::span(out));
  });
}

}  // namespace

void bind_timing(py::module_& m) {
  m.def(
      "_time_neighborhoods_from_derivatives",
      [](py::handle P, py::handle Pu, py::handle Pv, py::handle Puu, py::handle Puv, py::handle Pvv,
         int repeats) {
        const std::array<py::handle, 6> d{P, Pu, Pv, Puu, Puv, Pvv};
        return is_float32(P) ? time_from_derivatives<float>(d, repeats)
                             : time_from_derivatives<double>(d, repeats);
      },
      "Best seconds of the C++ batched neighborhoods_from_derivatives (output allocated per call)");
}

}  // namespace dgtex::python
