/*
 * Timing helpers shared by the benchmarks in tools/ (each bench is one .c file; include this as
 * "benchutil.h").
 */
#ifndef GRECOSIM_BENCHUTIL_H
#define GRECOSIM_BENCHUTIL_H

#include <stdlib.h>
#include <math.h>
#include <time.h>

#include "grecosim/mesh.h"

/* Monotonic clock, seconds. */
static inline double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* qsort comparison of doubles, ascending. */
static inline int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorts v[0..n) and returns v[n / 2]. */
static inline double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    return v[n / 2];
}

/* z = 0.05 sin(12 x) cos(9 y) over the unit square, n x n cells: 2 n^2 triangles with smooth
 * normals (also used by tests/test_render_mt.c). */
static inline int bench_wavy_grid(gs_mesh *m, int n)
{
    int i, j;
    gs_mesh_init(m);
    if (gs_mesh_reserve(m, (size_t)(n + 1) * (n + 1), (size_t)2 * n * n, 1))
        return -1;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double x = (double)i / n - 0.5, y = (double)j / n - 0.5;
            double z = 0.05 * sin(12 * x) * cos(9 * y);
            double zx = 0.6 * cos(12 * x) * cos(9 * y), zy = -0.45 * sin(12 * x) * sin(9 * y);
            uint32_t idx;
            if (gs_mesh_add_vertex(m, gs_v3(x, y, z), gs_v3_unit(gs_v3(-zx, -zy, 1)), &idx))
                return -1;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)(n + 1), d = c + 1;
            if (gs_mesh_add_face(m, a, b, d, 0) || gs_mesh_add_face(m, a, d, c, 0))
                return -1;
        }
    return 0;
}

/* The wavy 224 x 224 grid: 100,352 triangles (the 100k-triangle benchmark mesh). */
static inline int bench_wavy_mesh(gs_mesh *m) { return bench_wavy_grid(m, 224); }

#endif
