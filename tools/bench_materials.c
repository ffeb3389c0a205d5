/*
 * grecosim benchmark (make bench): the cost of materials.  The NASA almond and the
 * 100,000-triangle wavy mesh, 4 aspects through gs_rcs_run with one thread, at 1 and at 65
 * frequencies, in three set-ups:
 *   pec   mats = NULL: the PEC chain (the 65-frequency sweep uses the phase recurrence);
 *   one   every face impedance eta = 0.4+0.2j: the polarimetric sum, no ID pass;
 *   two   the faces with x > 0 impedance, the others PEC: the polarimetric sum and the ID pass.
 * Medians of REPS runs; one machine-readable line per case:
 *   bench_materials case=NAME nfreq=N pec_ms=.. one_ms=.. two_ms=.. ratio_one=.. ratio_two=..
 * ratio_* = *_ms / pec_ms (the whole aspect: render, decode, model terms, sums).
 */
#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/greco.h"
#include "grecosim/targets.h"

#include "benchutil.h"

#define REPS 5

static void fail(const gs_err *err)
{
    fprintf(stderr, "bench_materials: %s\n", err->msg);
    exit(1);
}

static double run_ms(const gs_mesh *m, const gs_material *mats, const char *freqs)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err err;
    gs_machine mach;
    double t[REPS], t0;
    int r;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = &mach;
    if (gs_sweep_parse("90", "--theta", &job.theta_deg, &err) || gs_sweep_parse("0:45:15", "--phi", &job.phi_deg, &err) ||
        gs_sweep_parse(freqs, "--freq", &job.freq_hz, &err))
        fail(&err);
    job.req.ppw = 16;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = 1;
    job.terms.subpixel_edges.on = 1;
    job.threads = 1;
    job.terms.materials.mats = mats;
    for (r = 0; r < REPS; r++) {
        t0 = now_s();
        if (gs_rcs_run(&job, &rows, &n, NULL, &err))
            fail(&err);
        t[r] = 1e3 * (now_s() - t0);
        free(rows);
    }
    return median(t, REPS);
}

static void bench_case(const char *name, gs_mesh *m)
{
    static const char *freqs[2] = {"9.92e9", "8e9:9.92e9:30e6"};
    gs_material *one, *two;
    uint16_t id;
    size_t f, k;
    int i;
    if (gs_mesh_material(m, "bench_half", &id)) {
        fprintf(stderr, "bench_materials: out of memory\n");
        exit(1);
    }
    one = calloc(m->nmats, sizeof *one);
    two = calloc(m->nmats, sizeof *two);
    if (!one || !two) {
        fprintf(stderr, "bench_materials: out of memory\n");
        exit(1);
    }
    for (k = 0; k < m->nmats; k++) {
        one[k].kind = GS_MAT_IMPEDANCE;
        one[k].eta = 0.4 + 0.2 * I;
        two[k].kind = GS_MAT_PEC;
    }
    two[id] = one[0];
    for (f = 0; f < m->nfaces; f++)
        if (m->pos[m->tri[f][0]].x > 0)
            m->mat[f] = id;
    for (i = 0; i < 2; i++) {
        gs_sweep sw;
        gs_err err;
        double pec = run_ms(m, NULL, freqs[i]), o = run_ms(m, one, freqs[i]), t = run_ms(m, two, freqs[i]);
        if (gs_sweep_parse(freqs[i], "--freq", &sw, &err))
            fail(&err);
        printf("bench_materials case=%s nfreq=%zu pec_ms=%.2f one_ms=%.2f two_ms=%.2f ratio_one=%.2f ratio_two=%.2f\n", name,
               sw.n, pec, o, t, o / pec, t / pec);
    }
    free(one);
    free(two);
}

int main(void)
{
    gs_mesh m;
    gs_err err;
    gs_mesh_init(&m);
    if (gs_target_build("almond", GS_C0 / 9.92e9 * GS_DEFAULT_CHORD_WAVELENGTHS, &m, &err))
        fail(&err);
    bench_case("almond", &m);
    gs_mesh_release(&m);
    if (bench_wavy_mesh(&m) || gs_mesh_find_edges(&m, 30 * GS_PI / 180)) {
        fprintf(stderr, "bench_materials: mesh\n");
        return 1;
    }
    bench_case("wavy100k", &m);
    gs_mesh_release(&m);
    return 0;
}
