#!/usr/bin/env python3
"""The peer baseline of bench_facets (docs/performance.md, "Facets and peers"): an exact vectorised
facet-PO sum in numpy, without visibility (so right for convex bodies only), per aspect.

The mesh is tools/bench_facets.c's icosphere (radius 0.5 m, 20 4^level flat faces), built the same
way here; at 10 GHz, over the lit faces (n . r > 0), each face's integral of e^{j 2k r.x} in the
divided-difference form (the heights sorted; the series for spans under a radian).  Prints the
median of 7 aspects, ms, for 20,480 and 81,920 facets.  make bench runs it when numpy imports.
"""
import sys
import time

import numpy as np


def icosphere(level, r=0.5):
    t = (1 + 5 ** 0.5) / 2
    v = np.array([(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                  (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)], float)
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    unit = lambda a: a / np.linalg.norm(a, axis=-1, keepdims=True)
    tri = unit(v[np.array(f)])
    for _ in range(level):
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        ab, bc, ca = unit(a + b), unit(b + c), unit(c + a)
        tri = np.concatenate([np.stack(x, 1) for x in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return r * tri


def facet_po(tri, rdir, freq):
    """sum over lit faces of (n . r) integral e^{j q r.x} dA, q = 2k (m^2)."""
    q = 4 * np.pi * freq / 299792458.0
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(n, axis=1)
    nr = n @ rdir / area2
    lit = nr > 0
    h = np.sort(tri[lit] @ rdir, axis=1) * q            # phases y0 <= y1 <= y2
    A2 = area2[lit] * nr[lit]                           # twice the projected area
    a, b, D = 0.5 * (h[:, 1] - h[:, 0]), 0.5 * (h[:, 2] - h[:, 1]), h[:, 2] - h[:, 0]
    e0 = np.exp(1j * h[:, 0])
    sa = np.sinc(a / np.pi)
    sb = np.sinc(b / np.pi)
    f01 = e0 * np.exp(1j * a) * sa
    f12 = e0 * np.exp(1j * (2 * a + b)) * sb
    big = D >= 1
    dd = np.empty_like(e0)
    dd[big] = (f12[big] - f01[big]) / (1j * D[big])
    s = ~big                                            # the series, 18 terms
    d1, d2 = 2 * a[s], D[s]
    hn, p1, fact, jn, acc = np.ones_like(d1), np.ones_like(d1), 2.0, 1.0 + 0j, np.zeros(d1.shape, complex)
    for k in range(19):
        if k:
            p1 = p1 * d1
            hn = d2 * hn + p1
            fact *= k + 2
            jn *= 1j
        acc += jn * hn / fact
    dd[s] = e0[s] * acc
    return np.sum(A2 * dd)


def main():
    for level in (5, 6):
        tri = icosphere(level)
        times = []
        for i in range(7):
            th, ph = np.radians(20 + 17 * i), np.radians(10 + 41 * i)
            r = np.array([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)])
            t0 = time.perf_counter()
            facet_po(tri, r, 10e9)
            times.append(time.perf_counter() - t0)
        print("  numpy exact facet sum (no visibility), icosphere %6d facets: %.2f ms per aspect (median of 7)"
              % (len(tri), 1e3 * sorted(times)[3]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
