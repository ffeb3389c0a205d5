/*
 * The facet path and the pixel path against peers, per aspect, in one run (docs/performance.md,
 * "Facets and peers").
 *
 *   1. The facet path on a flat convex mesh (an icosphere of 81,920 facets, r 0.5 m, 10 GHz, the
 *      default chain but --edges none, one thread, gs_rcs_run over 7 aspects, which draws the
 *      face-ID frame alone): time per aspect, and a uniform sweep of 256 frequencies against one
 *      frequency (the issue asks at most 4 times).  The same mesh's
 *      exact vectorised facet sum without visibility in numpy is tools/bench_facets_numpy.py
 *      (make bench runs it when numpy is there).
 *   2. The in-tree OSMesa baseline: the same mesh rendered by Mesa (gs_render_osmesa_gl: object
 *      metres through GL matrices, normals in colour, 24-bit depth), both read back, the same
 *      tangent-plane PO summed (gs_po_frame_decode without window, gs_po_integral with the sinc
 *      quadrature); against grecosim's default chain (gs_eval_aspect: its renderer, ID frames,
 *      decode, every term), for a 100k-triangle sphere and a 100k-triangle almond at 1024 px,
 *      10 GHz, one thread each (Mesa's llvmpipe may run its own threads: LP_NUM_THREADS).
 *      Prints the per-aspect ratio grecosim / baseline.
 * Medians of 7 aspects, interleaved.
 *
 * `bench_facets one sphere|almond|facets` runs one aspect of grecosim's chain alone (the first
 * aspect of the peer comparison; for `facets`, one frequency of the facet path through gs_rcs_run),
 * for profilers (callgrind, perf: docs/performance.md).
 */
#include "benchutil.h"

#include "grecosim/osmesa.h"
#include "grecosim/run.h"
#include "grecosim/targets.h"

#include <stdio.h>
#include <string.h>

#define NREP 7

/* Icosphere of radius r subdivided `level` times: 20 4^level flat faces. */
static int icosphere(gs_mesh *m, double r, int level)
{
    const double t = (1 + sqrt(5.0)) / 2;
    static const int f0[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                  {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                  {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    gs_vec3 v0[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    size_t nf = 20, cap = 20, f, k;
    gs_vec3 (*tri)[3];
    int l;
    for (l = 0; l < level; l++)
        cap *= 4;
    tri = malloc(cap * sizeof *tri);
    if (!tri)
        return -1;
    for (f = 0; f < 20; f++)
        for (k = 0; k < 3; k++)
            tri[f][k] = gs_v3_unit(v0[f0[f][k]]);
    for (l = 0; l < level; l++) {
        size_t n = nf;
        for (f = 0; f < n; f++) {
            gs_vec3 a = tri[f][0], b = tri[f][1], c = tri[f][2];
            gs_vec3 ab = gs_v3_unit(gs_v3_add(a, b)), bc = gs_v3_unit(gs_v3_add(b, c)), ca = gs_v3_unit(gs_v3_add(c, a));
            gs_vec3 t4[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
            memcpy(tri[f], t4[0], sizeof t4[0]);
            memcpy(tri[nf++], t4[1], sizeof t4[1]);
            memcpy(tri[nf++], t4[2], sizeof t4[2]);
            memcpy(tri[nf++], t4[3], sizeof t4[3]);
        }
    }
    gs_mesh_init(m);
    for (f = 0; f < nf; f++) {
        uint32_t ix[3];
        for (k = 0; k < 3; k++)
            gs_mesh_add_vertex(m, gs_v3_scale(tri[f][k], r), gs_v3(0, 0, 1), &ix[k]);
        gs_mesh_add_face(m, ix[0], ix[1], ix[2], 0);
    }
    free(m->nrm);
    m->nrm = NULL;
    free(tri);
    return 0;
}

/* A built-in target tessellated to about n triangles (the chord scaled twice). */
static int target_near(const char *spec, size_t n, gs_mesh *m)
{
    gs_err err;
    double chord = 1e-3;
    int it;
    for (it = 0; it < 4; it++) {
        gs_mesh_init(m);
        if (gs_target_build(spec, chord, m, &err)) {
            fprintf(stderr, "bench_facets: %s: %s\n", spec, err.msg);
            return -1;
        }
        if (m->nfaces > 0.9 * n && m->nfaces < 1.1 * n)
            return 0;
        chord *= (double)m->nfaces / (double)n; /* faces ~ 1 / chord */
        if (it < 3)
            gs_mesh_release(m);
    }
    return 0;
}

static void aspect(int i, double *th, double *ph)
{
    *th = 20 + 17 * i;
    *ph = 10 + 41 * i;
}

/* Seconds per aspect of grecosim's chain (gs_eval_aspect) and, with base, of the OSMesa baseline. */
static void peer(const char *name, const gs_mesh *m, int res, int facets_only)
{
    gs_machine mach;
    gs_rcs_job job;
    gs_eval *e;
    gs_rcs_row row;
    gs_err err;
    double tg[NREP], tb[NREP];
    gs_frame fb;
    gs_po_frame pf;
    int i;
    (void)facets_only;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, m, &mach);
    job.freq_hz = gs_sweep_point(10e9);
    job.req.res = res;
    job.threads = 1;
    memset(&fb, 0, sizeof fb);
    gs_po_frame_init(&pf);
    if (gs_eval_open(&e, &job, &err)) {
        fprintf(stderr, "bench_facets: %s\n", err.msg);
        return;
    }
    for (i = 0; i < NREP; i++) {
        double th, ph, t0, f = 10e9;
        gs_view v;
        gs_view_req req = job.req;
        int capped;
        double complex I0;
        aspect(i, &th, &ph);
        t0 = now_s();
        if (gs_eval_aspect(e, th, ph, NULL, &row, NULL, &err)) {
            fprintf(stderr, "bench_facets: %s\n", err.msg);
            break;
        }
        tg[i] = now_s() - t0;
        req.freq_hz = f;
        t0 = now_s();
        if (gs_view_fit(&v, m, th * GS_PI / 180, ph * GS_PI / 180, &req, &capped, &err) ||
            gs_render_osmesa_gl(&mach, m, &v, &fb, NULL, &err) || gs_po_frame_decode(&pf, &fb, &v, 0, &err)) {
            fprintf(stderr, "bench_facets: baseline: %s\n", err.msg);
            break;
        }
        gs_po_integral(&pf, GS_QUAD_SINC, &f, 1, &I0);
        tb[i] = now_s() - t0;
    }
    if (i == NREP) {
        double g = median(tg, NREP), b = median(tb, NREP);
        printf("  %-34s %7zu faces %4d px: grecosim %8.1f ms  OSMesa baseline %8.1f ms  grecosim/baseline %.2f "
               "(baseline/grecosim %.2fx)\n", name, m->nfaces, res, 1e3 * g, 1e3 * b, g / b, b / g);
    }
    gs_eval_close(e);
    gs_frame_release(&fb);
    gs_po_frame_release(&pf);
}

/* Seconds per aspect of gs_rcs_run over NREP aspects (the run leaves the GRECO frame out where
 * every face is on the facet path), median of 3 runs. */
static double run_per_aspect(gs_rcs_job *job)
{
    double t[3];
    int r;
    for (r = 0; r < 3; r++) {
        gs_rcs_row *rows = NULL;
        size_t n = 0;
        gs_err err;
        double t0 = now_s();
        if (gs_rcs_run(job, &rows, &n, NULL, &err)) {
            fprintf(stderr, "bench_facets: %s\n", err.msg);
            return NAN;
        }
        t[r] = (now_s() - t0) / NREP;
        free(rows);
    }
    return median(t, 3);
}

/* The facet path alone: per aspect, one frequency and 256. */
static void facet_path(const gs_mesh *m)
{
    gs_machine mach;
    gs_rcs_job j1, j256;
    double a, b;
    gs_machine_default(&mach);
    gs_rcs_job_init(&j1, m, &mach);
    j1.freq_hz = gs_sweep_point(10e9);
    j1.threads = 1;
    j1.terms.edge_currents.mode = GS_EDGES_NONE;
    j1.theta_deg.start = 20;
    j1.theta_deg.step = 17;
    j1.theta_deg.stop = 20 + 17 * (NREP - 1);
    j1.theta_deg.n = NREP;
    j1.phi_deg = gs_sweep_point(37);
    j256 = j1;
    j256.freq_hz.start = 8e9;
    j256.freq_hz.stop = 10e9;
    j256.freq_hz.step = 2e9 / 255;
    j256.freq_hz.n = 256;
    a = run_per_aspect(&j1);
    b = run_per_aspect(&j256);
    printf("  facet path (gs_rcs_run), icosphere %zu facets r 0.5 m, 16 px/lambda at 10 GHz, --edges none, 1 thread,\n"
           "  %d aspects, median of 3 runs: one frequency %.2f ms per aspect; 256 frequencies (8..10 GHz, the\n"
           "  recurrence) %.2f ms: %.2f x one (at most 4 asked)\n", m->nfaces, NREP, 1e3 * a, 1e3 * b, b / a);
}

/* One aspect of grecosim's chain on mesh m (the profiling mode). */
static int one_aspect(const gs_mesh *m, int facets)
{
    gs_machine mach;
    gs_rcs_job job;
    gs_err err;
    double th, ph;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, m, &mach);
    job.freq_hz = gs_sweep_point(10e9);
    job.threads = 1;
    aspect(0, &th, &ph);
    if (facets) {
        gs_rcs_row *rows = NULL;
        size_t n = 0;
        job.terms.edge_currents.mode = GS_EDGES_NONE;
        job.theta_deg = gs_sweep_point(th);
        job.phi_deg = gs_sweep_point(ph);
        if (gs_rcs_run(&job, &rows, &n, NULL, &err)) {
            fprintf(stderr, "bench_facets: %s\n", err.msg);
            return 1;
        }
        free(rows);
    } else {
        gs_eval *e;
        gs_rcs_row row;
        job.req.res = 1024;
        if (gs_eval_open(&e, &job, &err) || gs_eval_aspect(e, th, ph, NULL, &row, NULL, &err)) {
            fprintf(stderr, "bench_facets: %s\n", err.msg);
            return 1;
        }
        gs_eval_close(e);
    }
    printf("bench_facets one: %zu faces, one aspect (%.0f, %.0f)\n", m->nfaces, th, ph);
    return 0;
}

int main(int argc, char **argv)
{
    gs_mesh ico, sph, alm;
    if (argc > 2 && strcmp(argv[1], "one") == 0) {
        gs_mesh m;
        int rc;
        gs_mesh_init(&m);
        if (strcmp(argv[2], "facets") == 0)
            rc = icosphere(&m, 0.5, 6) ? 1 : one_aspect(&m, 1);
        else if (strcmp(argv[2], "sphere") == 0 || strcmp(argv[2], "almond") == 0)
            rc = target_near(strcmp(argv[2], "sphere") == 0 ? "sphere:r=0.5" : "almond", 100000, &m) ? 1
                                                                                            : one_aspect(&m, 0);
        else {
            fprintf(stderr, "bench_facets: one: unknown case '%s' (sphere, almond, facets)\n", argv[2]);
            return 2;
        }
        gs_mesh_release(&m);
        return rc;
    }
    printf("bench_facets: per aspect, medians of %d aspects\n", NREP);
    if (icosphere(&ico, 0.5, 6))
        return 1;
    facet_path(&ico);
    if (argc > 1 && strcmp(argv[1], "facets") == 0) { /* the facet path alone (profiling) */
        gs_mesh_release(&ico);
        return 0;
    }
    if (!gs_osmesa_version()) {
        printf("  (no OSMesa in this build: the peer baseline is skipped)\n");
        gs_mesh_release(&ico);
        return 0;
    }
    printf("  OSMesa: %s\n", gs_osmesa_version());
    peer("icosphere (flat, facet path)", &ico, 1024, 1);
    if (target_near("sphere:r=0.5", 100000, &sph) == 0) {
        peer("sphere r 0.5 m (smooth, pixel path)", &sph, 1024, 0);
        gs_mesh_release(&sph);
    }
    if (target_near("almond", 100000, &alm) == 0) {
        peer("almond (smooth, pixel path)", &alm, 1024, 0);
        gs_mesh_release(&alm);
    }
    gs_mesh_release(&ico);
    return 0;
}
