/*
 * NURBS tessellation benchmark (make bench): time (median of REPS runs) and triangle count
 * against the chordal tolerance for a single-face unit sphere, the unit sphere in 8 patches
 * (gs_nurbs_surface_split) and a cube + cylinder model with trimmed caps; then the evaluation
 * rate of gs_nurbs_surface_derivs with nder = 2 (points with first and second derivatives per
 * second) on the sphere.  One machine-readable line per case:
 *   bench case=NAME tol=T tess_ms=.. tris=.. max_err=.. tris_per_s=..
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"

#include "benchutil.h"

#define REPS 5
#define PI 3.14159265358979323846
#define EVAL_POINTS 2000000

static void fail(const char *what, const gs_err *err)
{
    fprintf(stderr, "bench_tess: %s: %s\n", what, err->msg);
    exit(1);
}

static void add_surface(gs_nurbs_model *md, const gs_nurbs_surface *s, int reversed,
                        const gs_trim_loop *loop)
{
    gs_nurbs_face f;
    gs_err err;
    gs_nurbs_face_init(&f);
    if (gs_nurbs_surface_copy(&f.surf, s, &err) != GS_OK)
        fail("copy", &err);
    f.reversed = reversed;
    if (loop) {
        f.nloops = 1;
        f.loops = calloc(1, sizeof *f.loops);
        f.loops[0].ncurves = loop->ncurves;
        f.loops[0].curves = calloc((size_t)loop->ncurves, sizeof *f.loops[0].curves);
        if (gs_nurbs_curve_copy(&f.loops[0].curves[0], &loop->curves[0], &err) != GS_OK)
            fail("copy", &err);
    }
    if (gs_nurbs_model_add_face(md, &f, &err) != GS_OK)
        fail("add_face", &err);
}

static void sphere_model(gs_nurbs_model *md)
{
    gs_nurbs_surface s;
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    add_surface(md, &s, 0, NULL);
    gs_nurbs_surface_release(&s);
}

static void sphere8_model(gs_nurbs_model *md)
{
    gs_nurbs_surface s, rest, piece, lo, hi;
    double cuts[3] = {0.25, 0.5, 0.75};
    gs_err err;
    int k;
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_init(&rest);
    gs_nurbs_surface_init(&piece);
    gs_nurbs_surface_init(&lo);
    gs_nurbs_surface_init(&hi);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    gs_nurbs_surface_copy(&rest, &s, NULL);
    for (k = 0; k <= 3; k++) {
        if (k < 3) {
            if (gs_nurbs_surface_split(&piece, &rest, &rest, GS_NURBS_U, cuts[k], &err) != GS_OK)
                fail("split", &err);
        } else {
            gs_nurbs_surface_copy(&piece, &rest, NULL);
        }
        if (gs_nurbs_surface_split(&lo, &hi, &piece, GS_NURBS_V, 0.5, &err) != GS_OK)
            fail("split", &err);
        add_surface(md, &lo, 0, NULL);
        add_surface(md, &hi, 0, NULL);
    }
    gs_nurbs_surface_release(&s);
    gs_nurbs_surface_release(&rest);
    gs_nurbs_surface_release(&piece);
    gs_nurbs_surface_release(&lo);
    gs_nurbs_surface_release(&hi);
}

/* A unit cube at x in [2, 3] and a cylinder r = 0.5, height 1.2 with caps trimmed by circles. */
static void cube_cyl_model(gs_nurbs_model *md)
{
    static const double F[6][3][3] = {
        {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}},
        {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 0}},
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 0, 1}}};
    gs_nurbs_surface s;
    gs_trim_loop loop;
    gs_nurbs_curve circle;
    gs_vec3 seam;
    int k;
    gs_nurbs_surface_init(&s);
    for (k = 0; k < 6; k++) {
        gs_vec3 p00 = gs_v3(2 + F[k][0][0], F[k][0][1], F[k][0][2]),
                p10 = gs_v3(2 + F[k][1][0], F[k][1][1], F[k][1][2]),
                p01 = gs_v3(2 + F[k][2][0], F[k][2][1], F[k][2][2]);
        gs_nurbs_surface_bilinear(&s, p00, p10, p01, gs_v3_sub(gs_v3_add(p10, p01), p00), NULL);
        add_surface(md, &s, 0, NULL);
    }
    gs_nurbs_surface_cylinder(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1.2), 0.5, NULL);
    seam = gs_nurbs_surface_point(&s, 0, 0);
    add_surface(md, &s, 0, NULL);
    gs_nurbs_curve_init(&circle);
    gs_nurbs_curve_arc(&circle, gs_v3(0.5, 0.5, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.5,
                       atan2(seam.y, seam.x), atan2(seam.y, seam.x) + 2 * PI, NULL);
    loop.ncurves = 1;
    loop.curves = &circle;
    for (k = 0; k < 2; k++) {
        double z = k ? 1.2 : 0.0;
        gs_nurbs_surface_bilinear(&s, gs_v3(-0.5, -0.5, z), gs_v3(0.5, -0.5, z),
                                  gs_v3(-0.5, 0.5, z), gs_v3(0.5, 0.5, z), NULL);
        add_surface(md, &s, k == 0, &loop);
    }
    gs_nurbs_curve_release(&circle);
    gs_nurbs_surface_release(&s);
}

static void run_case(const char *name, const gs_nurbs_model *md, double tol)
{
    double t[REPS], ms;
    gs_tess_report rep;
    gs_err err;
    int r;
    for (r = 0; r < REPS; r++) {
        gs_mesh m;
        double t0;
        gs_mesh_init(&m);
        t0 = now_s();
        if (gs_nurbs_model_tessellate(md, tol, &m, &rep, &err) != GS_OK)
            fail(name, &err);
        t[r] = now_s() - t0;
        gs_mesh_release(&m);
    }
    ms = 1e3 * median(t, REPS);
    printf("  %-22s %9.0e %10zu %11.3g %10.1f %12.3g\n", name, tol, rep.ntris, rep.max_err_m, ms,
           rep.ntris / (ms * 1e-3));
    printf("bench case=%s tol=%g tess_ms=%.2f tris=%zu max_err=%.4g tris_per_s=%.4g\n", name, tol,
           ms, rep.ntris, rep.max_err_m, rep.ntris / (ms * 1e-3));
}

static void eval_rate(void)
{
    gs_nurbs_surface s;
    gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM];
    double t[REPS], sink = 0, rate;
    uint64_t seed = 88172645463325252ull;
    int r, i;
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    for (r = 0; r < REPS; r++) {
        double t0 = now_s();
        for (i = 0; i < EVAL_POINTS; i++) {
            double u, v;
            seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
            u = (double)(seed >> 11) / 9007199254740992.0;
            v = (double)((seed >> 3) & 0xffffff) / 16777216.0;
            gs_nurbs_surface_derivs(&s, u, v, 2, d, NULL);
            sink += d[2][0].x + d[0][2].y;
        }
        t[r] = now_s() - t0;
    }
    rate = EVAL_POINTS / median(t, REPS);
    printf("  evaluation: gs_nurbs_surface_derivs nder=2 on the sphere (degrees 2x2, rational): "
           "%.3g points/s (checksum %.3g)\n", rate, sink);
    printf("bench case=nurbs_eval_nder2 points_per_s=%.4g\n", rate);
    gs_nurbs_surface_release(&s);
}

int main(void)
{
    gs_nurbs_model sph, sph8, cc;
    double tols[3] = {1e-2, 1e-3, 1e-4};
    int k;
    gs_nurbs_model_init(&sph);
    gs_nurbs_model_init(&sph8);
    gs_nurbs_model_init(&cc);
    sphere_model(&sph);
    sphere8_model(&sph8);
    cube_cyl_model(&cc);
    printf("NURBS tessellation (median of %d runs; unit sphere, sizes ~1-3 m)\n", REPS);
    printf("  %-22s %9s %10s %11s %10s %12s\n", "model", "tol_m", "triangles", "max_err_m",
           "time_ms", "tris/s");
    for (k = 0; k < 3; k++)
        run_case("sphere_1face", &sph, tols[k]);
    for (k = 0; k < 3; k++)
        run_case("sphere_8patch", &sph8, tols[k]);
    for (k = 0; k < 3; k++)
        run_case("cube+cylinder_9face", &cc, tols[k]);
    eval_rate();
    gs_nurbs_model_release(&sph);
    gs_nurbs_model_release(&sph8);
    gs_nurbs_model_release(&cc);
    return 0;
}
