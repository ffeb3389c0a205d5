/*
 * grecosim benchmark (make bench): the cost of the GO check (gs_go_estimate: the specular search
 * and the curvature fits, src/greco/curvature.c) against the rest of an aspect (render, decode,
 * the PO sum at one frequency) on the same frame.  Medians of REPS; one line per case:
 *   bench_curv case=NAME res=N width=.. height=.. points=.. go_ms=.. frame_ms=.. ratio=..
 * frame_ms: render + decode + pixel sum (without the model terms); ratio = go_ms / frame_ms.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/curvature.h"
#include "grecosim/greco.h"
#include "grecosim/targets.h"

#include "benchutil.h"

#define REPS 7

static void fail(const gs_err *err)
{
    fprintf(stderr, "bench_curv: %s\n", err->msg);
    exit(1);
}

static void run_case(const char *name, const char *spec, int res, double theta, double phi)
{
    gs_machine mach;
    gs_mesh m;
    gs_view v;
    gs_view_req req = {10e9, 16, res, GS_HW_MAX_VIEWPORT, 2};
    gs_frame fb = {0};
    gs_po_frame pf;
    gs_go_est go;
    gs_err err;
    double tf[REPS], tg[REPS], f = 10e9;
    double complex ipo;
    int capped, r;
    gs_machine_default(&mach);
    gs_mesh_init(&m);
    gs_po_frame_init(&pf);
    if (gs_target_build(spec, GS_C0 / f * GS_DEFAULT_CHORD_WAVELENGTHS, &m, &err) ||
        gs_view_fit(&v, &m, theta * GS_PI / 180, phi * GS_PI / 180, &req, &capped, &err))
        fail(&err);
    for (r = 0; r < REPS; r++) {
        double t0 = now_s(), t1, t2;
        if (gs_render_fast(&mach, &m, &v, &fb, NULL, &err) || gs_po_frame_decode(&pf, &fb, &v, 1, &err))
            fail(&err);
        gs_po_integral(&pf, GS_QUAD_SINC, &f, 1, &ipo);
        t1 = now_s();
        if (gs_go_estimate(&fb, &v, &go, &err))
            fail(&err);
        t2 = now_s();
        tf[r] = t1 - t0;
        tg[r] = t2 - t1;
    }
    {
        double mf = median(tf, REPS), mg = median(tg, REPS);
        printf("bench_curv case=%s res=%d width=%d height=%d points=%zu kind=%s go_ms=%.3f frame_ms=%.3f ratio=%.3f\n",
               name, res, v.width, v.height, go.n, gs_go_kind_name(go.kind), mg * 1e3, mf * 1e3, mg / mf);
    }
    gs_po_frame_release(&pf);
    gs_frame_release(&fb);
    gs_mesh_release(&m);
}

int main(void)
{
    printf("# median of %d repetitions; one aspect; GO check against render + decode + one pixel sum\n", REPS);
    run_case("sphere", "sphere:r=1", 1024, 30, 40);
    run_case("sphere", "sphere:r=1", 2048, 30, 40);
    run_case("ellipsoid", "ellipsoid", 1024, 60, 30);
    run_case("plate", "plate", 1024, 0, 0);
    run_case("almond", "almond", 1024, 0, 0);
    return 0;
}
