/*
 * grecosim benchmark (make bench): the antenna radiation integral (src/antenna).
 * A 60-lambda paraboloid, f/D = 0.4, cos^4 feed, 6 pixels per wavelength on the feed's view; a
 * pattern of 3 cuts (phi 0, 45, 90) of 1441 points each over +-10 deg.
 *   bench_antenna prepare_s=..     (render the feed's view and decode its pixels; median of REPS)
 *   bench_antenna backend=c|opencl threads=N rate_pd_per_s=..   (median of REPS over one cut)
 *   bench_antenna backend=c|opencl pattern_s=..   (the 3-cut pattern, once)
 *   bench_antenna quadrature_s=.. ratio=..   (the tests' Gauss-quadrature PO integral for the same
 *                                             pattern, once; ratio = C pattern / quadrature)
 * and the peak directivity against eps_ap (pi D / lambda)^2.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "grecosim/antenna.h"

#include "../tests/antenna_ref.h"
#include "benchutil.h"

#define REPS 3
#define NPT 1441

static void fail(const gs_err *err)
{
    fprintf(stderr, "bench_antenna: %s\n", err->msg);
    exit(1);
}

int main(void)
{
    const double lam = 1, freq = GS_C0 / lam, D = 60, f = 24, k = 2 * GS_PI / lam;
    static gs_vec3 dirs[3 * NPT];
    static double complex E[3 * 3 * NPT];
    gs_machine mach;
    gs_reflector r;
    gs_mesh mesh;
    gs_feed feed;
    gs_antenna ant;
    gs_ant_setup set;
    gs_err err;
    double t[REPS], t0, cpat = 0, gpk = 0;
    int i, c, rep;
    clock_t c0;

    gs_machine_default(&mach);
    gs_mesh_init(&mesh);
    memset(&set, 0, sizeof set);
    set.m = &mach;
    set.render = gs_render_fast;
    set.freq_hz = freq;
    set.ppw = 6;
    if (gs_reflector_parse("paraboloid:d=60,f=24", &r, &err) || gs_reflector_build(&r, lam / 300, &mesh, &err) ||
        gs_feed_parse("cos:n=4", &feed, &err) || gs_feed_place(&feed, r.focus_m, gs_v3(0, 0, -1), freq, &err))
        fail(&err);
    for (rep = 0; rep < REPS; rep++) {
        t0 = now_s();
        if (gs_antenna_prepare(&ant, &set, &mesh, NULL, &feed, &err))
            fail(&err);
        t[rep] = now_s() - t0;
        if (rep + 1 < REPS)
            gs_antenna_release(&ant);
    }
    printf("bench_antenna prepare_s=%.3f view=%dx%d pixels=%zu triangles=%zu\n", median(t, REPS), ant.view.width,
           ant.view.height, ant.px.n, mesh.nfaces);
    for (c = 0; c < 3; c++)
        for (i = 0; i < NPT; i++) {
            double tt = -10 + 20.0 * i / (NPT - 1), p = 45.0 * c;
            dirs[c * NPT + i] = gs_radar_dir(fabs(tt) * GS_PI / 180, (tt < 0 ? p + 180 : p) * GS_PI / 180);
        }
    for (c = 0; c < 2; c++) {
        const gs_ant_backend be = c ? GS_ANT_OPENCL : GS_ANT_C;
        gs_status st = GS_OK;
        double m;
        for (rep = 0; rep < REPS && !st; rep++) {
            t0 = now_s();
            st = gs_antenna_field(&ant, dirs, NPT, 1, 1, be, 2, E, &err);
            t[rep] = now_s() - t0;
        }
        if (st) {
            printf("bench_antenna backend=opencl skipped: %s\n", err.msg);
            continue;
        }
        m = median(t, REPS);
        (void)0;
        printf("bench_antenna backend=%s threads=2 pixels=%zu directions=%d rate_pd_per_s=%.3g%s\n", c ? "opencl" : "c",
               ant.px.n, NPT, (double)ant.px.n * NPT / m, c ? " (with the context's open and the upload)" : "");
        t0 = now_s();
        c0 = clock();
        if (gs_antenna_field(&ant, dirs, 3 * NPT, 1, 1, be, 2, E, &err))
            fail(&err);
        t0 = now_s() - t0;
        if (!c)
            cpat = t0;
        printf("bench_antenna backend=%s pattern_s=%.3f cpu_s=%.3f (3 cuts x %d points; cpu: this process, all "
               "threads)\n",
               c ? "opencl" : "c", t0, (double)(clock() - c0) / CLOCKS_PER_SEC, NPT);
    }
    for (i = 0; i < 3 * NPT; i++)
        gpk = fmax(gpk, gs_ant_gain(E + 3 * i));
    /* the tests' quadrature for the same pattern */
    {
        ref_refl rs;
        ref_feed rf;
        ref_pts rp;
        double complex Er[3];
        double theta0 = 2 * atan(D / (4 * f)), sum = 0, h = theta0 / 2000, eps;
        memset(&rs, 0, sizeof rs);
        rs.kind = REF_PARABOLOID, rs.f = f, rs.a = 0.5 * D;
        rf.dipole = 0, rf.n = 4;
        ref_feed_frame(&rf, rv(0, 0, f), rv(0, 0, 0));
        t0 = now_s();
        c0 = clock();
        if (ref_pts_build(&rs, &rf, k, (int)ceil(3 * rs.a) + 16, (int)ceil(8 * GS_PI * rs.a) + 32, &rp))
            return 1;
        for (i = 0; i < 3 * NPT; i++)
            ref_field(&rp, &rf, k, rv(dirs[i].x, dirs[i].y, dirs[i].z), 1, Er);
        t0 = now_s() - t0;
        printf("bench_antenna quadrature_s=%.3f cpu_s=%.3f points=%zu ratio=%.2f (C pattern / quadrature, wall; the "
               "quadrature on 1 thread, the C pattern on 2)\n",
               t0, (double)(clock() - c0) / CLOCKS_PER_SEC, rp.n, cpat / t0);
        ref_pts_free(&rp);
        for (i = 0; i <= 2000; i++) {
            double tt = i * h;
            sum += (i == 0 || i == 2000 ? 1 : i % 2 ? 4 : 2) * sqrt(10 * pow(cos(tt), 4)) * tan(0.5 * tt);
        }
        sum *= h / 3;
        eps = sum * sum / pow(tan(0.5 * theta0), 2);
        printf("bench_antenna D=60 f/D=0.4 n=4: peak directivity %.3f dBi, eps_ap (pi D/lambda)^2 %.3f dBi\n",
               10 * log10(gpk), 10 * log10(eps * pow(GS_PI * D / lam, 2)));
    }
    gs_antenna_release(&ant);
    gs_feed_release(&feed);
    gs_mesh_release(&mesh);
    return 0;
}
