#!/usr/bin/env python3
"""The Python package's overhead over the C++ batched calls it binds, in one process.

For N = 10⁶: dgtex.neighborhoods_from_derivatives (float64 and float32) and Texture.sample
(trilinear, float32), each timed as a Python call (arrays in, result object out) against the
same C++ batched call timed inside the extension (_core hooks: the output allocated per call,
as a C++ caller would; lookups prebuilt for the texture). Best of --repeats, interleaved.

    PYTHONPATH=build/release/python python3 bench/python/bench_bindings.py [--n 1000000]
"""
import argparse
import time

import numpy as np

import dgtex


def best(f, repeats):
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(1)
    rows = []

    for dtype in (np.float64, np.float32):
        d = [rng.normal(size=(a.n, 3)).astype(dtype) for _ in range(6)]
        py_t, cpp_t = [], []
        for _ in range(a.repeats):  # interleaved, so drift hits both alike
            py_t.append(best(lambda: dgtex.neighborhoods_from_derivatives(*d), 1))
            cpp_t.append(dgtex._core._time_neighborhoods_from_derivatives(*d, 1))
        rows.append((f"neighborhoods_from_derivatives, {np.dtype(dtype).name}", min(py_t),
                     min(cpp_t)))

    img = rng.uniform(0, 1, (1024, 1024, 3)).astype(np.float32)
    tex = dgtex.Texture(img)
    uv = rng.uniform(0, 1, (a.n, 2)).astype(np.float32)
    j = (rng.normal(size=(a.n, 2, 2)) * 4e-3).astype(np.float32)
    py_t, cpp_t = [], []
    for _ in range(a.repeats):
        py_t.append(best(lambda: tex.sample(uv, j, filter="trilinear"), 1))
        cpp_t.append(tex._time_sample(uv, j, "trilinear", 1))
    rows.append(("Texture.sample, trilinear, 1024² RGB", min(py_t), min(cpp_t)))

    print(f"N = {a.n}, best of {a.repeats}, dgtex {dgtex.__version__}")
    print("| call | Python | C++ batched call | ratio |")
    print("|---|---:|---:|---:|")
    for name, p, c in rows:
        print(f"| {name} | {p * 1e3:.1f} ms | {c * 1e3:.1f} ms | {p / c:.3f} |")


if __name__ == "__main__":
    main()
