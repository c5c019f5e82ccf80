#!/usr/bin/env python3
"""An independent cross-check of dgtex's mesh curvature (src/mesh/curvature.cpp), run by hand.

Rusinkiewicz (2004) written from the paper in the structure of trimesh2's need_curvatures, not
from dgtex's code: outward normals and convex-positive signs, each vertex frame rotated into the
face plane (dgtex rotates the face frame onto the vertex plane instead), trimesh2's corner areas
(dgtex uses Meyer et al.'s mixed areas), eigenvalues by numpy. Torus R = 3, r = 1, exact vertex
normals, the same regular 3n x n grid and diagonals as tests/mesh/mesh_test.cpp.

Needs python3-numpy (not a dgtex dependency). Output on 2026-12-16:
  48x16: tube (1/r) RMS 2.80e-03 max 4.21e-03; around RMS 9.24e-03
  96x32: tube (1/r) RMS 7.05e-04 max 1.07e-03; around RMS 2.34e-03
  192x64: tube (1/r) RMS 1.77e-04 max 2.68e-04; around RMS 5.88e-04
dgtex (mesh_test, MeshCurvature.TorusConvergesAtSecondOrder): tube 2.75e-3 / 7.0e-4 / 1.8e-4,
around 8.9e-3 / 2.2e-3 / 5.6e-4. The issue's reference "k1" (3e-3 / 8e-4 / 2e-4) is the tube.
"""
import numpy as np
R, r = 3.0, 1.0
def rot_coord_sys(u, v, new_n):
    n = np.cross(u, v); n /= np.linalg.norm(n)
    ndot = n @ new_n
    if ndot <= -1: return -u, -v
    perp = new_n - ndot * n
    dperp = (n + new_n) / (1 + ndot)
    return u - dperp * (perp @ u), v - dperp * (perp @ v)
def run(nu, nv):
    phi = 2 * np.pi * np.arange(nu) / nu; th = 2 * np.pi * np.arange(nv) / nv
    P = np.zeros((nv, nu, 3)); N = np.zeros((nv, nu, 3))
    for j in range(nv):
        for i in range(nu):
            c, s, ct, st = np.cos(phi[i]), np.sin(phi[i]), np.cos(th[j]), np.sin(th[j])
            P[j, i] = ((R + r * ct) * c, (R + r * ct) * s, r * st); N[j, i] = (ct * c, ct * s, st)
    P = P.reshape(-1, 3); N = N.reshape(-1, 3)
    idx = lambda i, j: (j % nv) * nu + (i % nu)
    F = []
    for j in range(nv):
        for i in range(nu):
            F.append((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1))); F.append((idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
    nvert = len(P)
    # initial vertex frames
    pd1 = np.zeros((nvert, 3))
    for f in F:
        pd1[f[0]] = P[f[1]] - P[f[0]]; pd1[f[1]] = P[f[2]] - P[f[1]]; pd1[f[2]] = P[f[0]] - P[f[2]]
    pd1 = np.cross(pd1, N); pd1 /= np.linalg.norm(pd1, axis=1)[:, None]; pd2 = np.cross(N, pd1)
    # corner areas (trimesh2's formula)
    ca = np.zeros((len(F), 3)); pa = np.zeros(nvert)
    for fi, f in enumerate(F):
        e = [P[f[2]] - P[f[1]], P[f[0]] - P[f[2]], P[f[1]] - P[f[0]]]
        area = 0.5 * np.linalg.norm(np.cross(e[0], e[1]))
        l2 = [e[k] @ e[k] for k in range(3)]
        ew = [l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]), l2[2] * (l2[0] + l2[1] - l2[2])]
        if ew[0] <= 0:
            ca[fi, 1] = -0.25 * l2[2] * area / (e[0] @ e[2]); ca[fi, 2] = -0.25 * l2[1] * area / (e[0] @ e[1]); ca[fi, 0] = area - ca[fi, 1] - ca[fi, 2]
        elif ew[1] <= 0:
            ca[fi, 2] = -0.25 * l2[0] * area / (e[1] @ e[0]); ca[fi, 0] = -0.25 * l2[2] * area / (e[1] @ e[2]); ca[fi, 1] = area - ca[fi, 2] - ca[fi, 0]
        elif ew[2] <= 0:
            ca[fi, 0] = -0.25 * l2[1] * area / (e[2] @ e[1]); ca[fi, 1] = -0.25 * l2[0] * area / (e[2] @ e[0]); ca[fi, 2] = area - ca[fi, 0] - ca[fi, 1]
        else:
            s = 0.5 * area / sum(ew)
            for k in range(3): ca[fi, k] = s * (ew[(k + 1) % 3] + ew[(k + 2) % 3])
        for k in range(3): pa[f[k]] += ca[fi, k]
    c1 = np.zeros(nvert); c12 = np.zeros(nvert); c2 = np.zeros(nvert)
    for fi, f in enumerate(F):
        e = [P[f[2]] - P[f[1]], P[f[0]] - P[f[2]], P[f[1]] - P[f[0]]]
        t = e[0] / np.linalg.norm(e[0]); n = np.cross(e[0], e[1]); b = np.cross(n, t); b /= np.linalg.norm(b)
        w = np.zeros((3, 3)); m = np.zeros(3)
        for k in range(3):
            u, v = e[k] @ t, e[k] @ b
            w[0, 0] += u * u; w[0, 1] += u * v; w[2, 2] += v * v
            dn = N[f[(k + 2) % 3]] - N[f[(k + 1) % 3]]
            dnu, dnv = dn @ t, dn @ b
            m += (dnu * u, dnu * v + dnv * u, dnv * v)
        w[1, 1] = w[0, 0] + w[2, 2]; w[1, 2] = w[0, 1]; w[1, 0] = w[0, 1]; w[2, 1] = w[1, 2]
        m = np.linalg.solve(w, m)
        for k in range(3):
            vj = f[k]
            ru, rv = rot_coord_sys(pd1[vj], pd2[vj], np.cross(t, b))
            u1, v1, u2, v2 = ru @ t, ru @ b, rv @ t, rv @ b
            ku = m[0] * u1 * u1 + m[1] * 2 * u1 * v1 + m[2] * v1 * v1
            kuv = m[0] * u1 * u2 + m[1] * (u1 * v2 + u2 * v1) + m[2] * v1 * v2
            kv = m[0] * u2 * u2 + m[1] * 2 * u2 * v2 + m[2] * v2 * v2
            wt = ca[fi, k] / pa[vj]
            c1[vj] += wt * ku; c12[vj] += wt * kuv; c2[vj] += wt * kv
    ktube = np.zeros(nvert); kring = np.zeros(nvert); et = []; er = []
    for vtx in range(nvert):
        ev = np.linalg.eigvalsh(np.array([[c1[vtx], c12[vtx]], [c12[vtx], c2[vtx]]]))
        j = vtx // nu; ct = np.cos(th[j])
        # tube curvature 1/r is the larger (|1| > |ring|); the ring one is the smaller
        et.append(ev[1] - 1 / r); er.append(ev[0] - ct / (R + r * ct))
    rms = lambda a: np.sqrt(np.mean(np.square(a)))
    print(f"{nu}x{nv}: tube (1/r) RMS {rms(et):.2e} max {np.max(np.abs(et)):.2e}; around RMS {rms(er):.2e}")
for res in (16, 32, 64): run(3 * res, res)
