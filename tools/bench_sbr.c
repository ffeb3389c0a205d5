/*
 * grecosim benchmark (make bench): the cost of multiple reflections.
 *
 * 1. The whole chain of one aspect (gs_rcs_run, one thread: view, render, decode, model terms,
 *    PO sums, and with --bounces 2 or 3 the rays and their sums) with 1, 2 and 3 bounces, for
 *    the triangular trihedral (a = 0.3 m) at boresight and the EMCC almond at (90, 30) deg, at
 *    one frequency (10 GHz; almond 9.92 GHz) and at 64 (6..10 GHz; almond 6..9.92), with each
 *    tracer.  Medians of REPS (9) runs, the ratios from the same run:
 *      bench_sbr case=NAME nfreq=N tracer=T b1_ms=.. b2_ms=.. b3_ms=.. ratio2=.. ratio3=.. trace3_ms=..
 *    ratioB = bB_ms / b1_ms; trace3_ms: the ray tracing part of b3 (gs_rcs_times.trace_s).
 * 2. The tracers alone: gs_sbr_trace on one rendered frame (3 bounces), own BVH against Embree,
 *    for the trihedral, the almond and the 100,000-triangle wavy mesh (benchutil.h) at theta 30:
 *      bench_sbr_tracer case=NAME faces=.. rays=.. hits2=.. hits3=.. contrib=.. bvh_ms=.. embree_ms=..
 *        ratio=.. bvh_mrays=.. embree_mrays=.. build_bvh_ms=.. build_embree_ms=..
 *    ratio = bvh_ms / embree_ms (above 1: Embree is faster); *_mrays: launched rays per second,
 *    millions; build_*: the tracer's build (gs_tracer_open).
 * Without Embree the embree fields are 0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/sbr.h"
#include "grecosim/targets.h"

#include "benchutil.h"

#define REPS 9

static void fail(const char *what, const gs_err *err)
{
    fprintf(stderr, "bench_sbr: %s: %s\n", what, err->msg);
    exit(1);
}

/* Median wall ms of gs_rcs_run over one aspect; *trace_ms the median tracing part. */
static double chain_ms(const gs_mesh *m, double th, double ph, double f0, double f1, int nf, int bounces,
                       gs_tracer_kind tracer, double *trace_ms)
{
    gs_machine mach;
    gs_rcs_job job;
    gs_err err;
    double t[REPS], tr[REPS];
    int r;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = &mach;
    job.theta_deg = (gs_sweep){th, th, 0, 1};
    job.phi_deg = (gs_sweep){ph, ph, 0, 1};
    job.freq_hz = nf > 1 ? (gs_sweep){f0, f1, (f1 - f0) / (nf - 1), (size_t)nf} : (gs_sweep){f1, f1, 0, 1};
    job.req.ppw = 16;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = 1;
    job.terms.subpixel_edges.on = 1;
    job.threads = 1;
    job.terms.sbr.bounces = bounces;
    job.terms.sbr.tracer = tracer;
    for (r = 0; r < REPS; r++) {
        gs_rcs_row *rows = NULL;
        size_t n = 0;
        gs_rcs_times tm;
        double t0 = now_s();
        if (gs_rcs_run(&job, &rows, &n, &tm, &err))
            fail("rcs", &err);
        t[r] = 1e3 * (now_s() - t0);
        tr[r] = 1e3 * tm.trace_s;
        free(rows);
    }
    if (trace_ms)
        *trace_ms = median(tr, REPS);
    return median(t, REPS);
}

static void bench_chain(const char *name, const gs_mesh *m, double th, double ph, double f0, double f1)
{
    int nfs[2] = {1, 64}, i, k;
    gs_tracer_kind kinds[2] = {GS_TRACER_BVH, GS_TRACER_EMBREE};
    for (i = 0; i < 2; i++)
        for (k = 0; k < 2; k++) {
            double b1, b2, b3, tr3;
            if (kinds[k] == GS_TRACER_EMBREE && !gs_tracer_have_embree())
                continue;
            b1 = chain_ms(m, th, ph, f0, f1, nfs[i], 1, kinds[k], NULL);
            b2 = chain_ms(m, th, ph, f0, f1, nfs[i], 2, kinds[k], NULL);
            b3 = chain_ms(m, th, ph, f0, f1, nfs[i], 3, kinds[k], &tr3);
            printf("bench_sbr case=%s nfreq=%d tracer=%s b1_ms=%.2f b2_ms=%.2f b3_ms=%.2f ratio2=%.2f ratio3=%.2f "
                   "trace3_ms=%.2f\n",
                   name, nfs[i], gs_tracer_kind_name(kinds[k]), b1, b2, b3, b2 / b1, b3 / b1, tr3);
            fflush(stdout);
        }
}

static void bench_tracer(const char *name, const gs_mesh *m, double th, double ph, double f)
{
    gs_machine mach;
    gs_view v;
    gs_view_req req = {f, 16, 0, 4096, 2};
    gs_frame fb = {0};
    gs_err err;
    gs_sbr s;
    double ms[2] = {0, 0}, build[2] = {0, 0};
    size_t rays = 0, h2 = 0, h3 = 0, nc = 0;
    int k;
    gs_machine_default(&mach);
    gs_sbr_init(&s);
    if (gs_view_fit(&v, m, th * GS_PI / 180, ph * GS_PI / 180, &req, NULL, &err) ||
        gs_render_fast(&mach, m, &v, &fb, NULL, &err))
        fail(name, &err);
    for (k = 0; k < 2; k++) {
        gs_tracer_kind kind = k ? GS_TRACER_EMBREE : GS_TRACER_BVH;
        gs_tracer *tr = NULL;
        double t[REPS], t0;
        int r;
        if (kind == GS_TRACER_EMBREE && !gs_tracer_have_embree())
            continue;
        t0 = now_s();
        if (gs_tracer_open(&tr, m, kind, &err))
            fail(name, &err);
        build[k] = 1e3 * (now_s() - t0);
        for (r = 0; r < REPS; r++) {
            t0 = now_s();
            if (gs_sbr_trace(&s, tr, m, NULL, &fb, &v, 3, GS_C0 / f, 0, &err))
                fail(name, &err);
            t[r] = 1e3 * (now_s() - t0);
        }
        ms[k] = median(t, REPS);
        rays = s.rays;
        h2 = s.reached[2];
        h3 = s.reached[3];
        nc = s.n;
        gs_tracer_close(tr);
    }
    printf("bench_sbr_tracer case=%s faces=%zu rays=%zu hits2=%zu hits3=%zu contrib=%zu bvh_ms=%.2f embree_ms=%.2f "
           "ratio=%.2f bvh_mrays=%.2f embree_mrays=%.2f build_bvh_ms=%.2f build_embree_ms=%.2f\n",
           name, m->nfaces, rays, h2, h3, nc, ms[0], ms[1], ms[1] > 0 ? ms[0] / ms[1] : 0.0, rays / ms[0] / 1e3,
           ms[1] > 0 ? rays / ms[1] / 1e3 : 0.0, build[0], build[1]);
    fflush(stdout);
    gs_sbr_release(&s);
    gs_frame_release(&fb);
}

int main(void)
{
    gs_mesh tri, alm, wavy;
    gs_err err;
    double t0 = acos(1 / sqrt(3.0)) * 180 / GS_PI;
    gs_mesh_init(&tri);
    gs_mesh_init(&alm);
    if (gs_target_build("trihedral:a=0.3", GS_C0 / 10e9 / 300, &tri, &err) ||
        gs_target_build("almond", GS_C0 / 9.92e9 / 300, &alm, &err))
        fail("targets", &err);
    if (bench_wavy_mesh(&wavy)) {
        fprintf(stderr, "bench_sbr: wavy mesh: out of memory\n");
        return 1;
    }
    bench_chain("trihedral", &tri, t0, 45, 6e9, 10e9);
    bench_chain("almond", &alm, 90, 30, 6e9, 9.92e9);
    bench_tracer("trihedral", &tri, t0, 45, 10e9);
    bench_tracer("almond", &alm, 90, 30, 9.92e9);
    bench_tracer("wavy100k", &wavy, 30, 20, 10e9);
    gs_mesh_release(&tri);
    gs_mesh_release(&alm);
    gs_mesh_release(&wavy);
    return 0;
}
