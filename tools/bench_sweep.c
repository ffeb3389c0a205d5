/*
 * grecosim benchmark (make bench): one aspect, 256 frequencies (6..10 GHz) against one (10 GHz),
 * the direct per-frequency pixel sum (gs_po_integral) against the uniform-sweep recurrence
 * (gs_po_integral_sweep), for the almond and a 100,000-triangle mesh at 1024 x 1024.  Medians of
 * several repetitions; one machine-readable line per case:
 *   bench_sweep case=NAME res=N covered=.. nfreq=256 render_ms=.. decode_ms=.. direct1_ms=..
 *     direct_ms=.. sweep1_ms=.. sweep_ms=.. model_ms=.. ratio_direct=.. ratio_sweep=.. max_db_diff=..
 * ratio_direct = (render + decode + direct sum at 256) / (render + decode + direct sum at 1);
 * ratio_sweep  = (render + decode + sweep sum at 256) / (render + decode + direct sum at 1);
 * max_db_diff: the largest |dB(sweep) - dB(direct)| over the 256 frequencies (sinc quadrature);
 * model_ms: the silhouette and edge terms at the 256 frequencies (not in the ratios).
 *
 * Then the sweep throughput, aspects x frequencies per second (render + decode + sums), per case:
 *   bench_sweep_tp case=NAME nfreq=256 threads=T c1_direct=.. c1_sweep=.. call_direct=.. call_sweep=..
 *     cl_direct=.. cl_sweep=.. clrun1_direct=.. clrun1_sweep=.. clrun_all_sweep=.. tp_ratio_direct=..
 *     tp_ratio_sweep=.. one_aspect_run1=.. one_aspect_run_all=..
 * c1_*: one aspect, one thread, C sums (direct per-frequency sum, uniform-sweep recurrence);
 * call_*: gs_rcs_run over 4 aspects on T = gs_default_threads() threads (C sums, the aspects in
 * parallel); cl_*: one aspect, the host's render and decode and the OpenCL sums (PoCL here uses
 * its own threads); clrun1_*, clrun_all_*: gs_rcs_run over the 4 aspects with compute OpenCL on 1
 * and on T threads (each thread its own context; includes gs_cl_open, the binary cache, PoCL's
 * lazy compile); tp_ratio_* = cl_* / c1_* (same method); one_aspect_run1, one_aspect_run_all:
 * gs_rcs_run of one aspect (recurrence, all its model terms) on 1 and on T threads (the aspect's
 * pixel sum split over the threads by pixel blocks), medians of 3.
 *   bench_sweep_host case=NAME threads=T render_ms=.. decode_ms=.. render_mt_ms=.. decode_mt_ms=..
 *     cl_sweep_hostmt=.. cl_direct_hostmt=.. tp_ratio_sweep_hostmt=..
 * the host's part on one and on T threads (gs_render_fast_mt, gs_po_frame_decode_mt), and the
 * OpenCL throughput with the host's part on T threads (tp_ratio_sweep_hostmt: against c1_sweep).
 *   bench_sweep_sums case=NAME c1_direct_ms=.. cl_direct_ms=.. sum_ratio_direct=.. c1_sweep_ms=..
 *     cl_sweep_ms=.. sum_ratio_sweep=.. c1_direct_over_cl_sweep=.. cl_max_rel_direct=.. cl_max_rel_sweep=..
 * the pixel sums alone at 256 frequencies (medians), their ratios for the same method, and the
 * largest |sigma_cl - sigma_c_direct| / sigma_c_direct over the frequencies.
 *   bench_sweep_frac case=NAME path=c_sweep|cl_sweep|cl_direct render=.. readback=0 sums=..
 * the fractions of an aspect's time in render + decode, frame readback (0: gs_render_fast draws
 * into host memory, there is no device frame to read back) and the pixel sums.
 * Without OpenCL (or without a device) the cl_ fields are 0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/greco.h"
#include "grecosim/po_cl.h"
#include "grecosim/targets.h"

#include "benchutil.h"

#define REPS 7
#define REPS_DIRECT 3
#define NF 256
#define NASP_RUN 4

static void fail(const gs_err *err)
{
    fprintf(stderr, "bench_sweep: %s\n", err->msg);
    exit(1);
}

static double db_of(double complex i, double f)
{
    double lam = GS_C0 / f;
    return gs_dbsm(4 * GS_PI / (lam * lam) * (creal(i) * creal(i) + cimag(i) * cimag(i)));
}

static double sigma_of(double complex i, double f)
{
    double lam = GS_C0 / f;
    return 4 * GS_PI / (lam * lam) * (creal(i) * creal(i) + cimag(i) * cimag(i));
}

/* Wall seconds of gs_rcs_run over naspect (1 or even) aspects around (theta, phi), 256 frequencies
 * 6..10 GHz. */
static double rcs_run_s(const gs_mesh *m, int res, double theta, double phi, int threads, int compute, int direct,
                        int naspect)
{
    gs_machine mach;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t nrows = 0;
    gs_rcs_times tm;
    gs_err err;
    double t0;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = &mach;
    job.theta_deg = (gs_sweep){theta, theta + 1, 1, naspect > 1 ? 2 : 1};
    job.phi_deg = (gs_sweep){phi, phi + 1, 1, naspect > 1 ? naspect / 2 : 1};
    job.freq_hz = (gs_sweep){6e9, 10e9, 4e9 / (NF - 1), NF};
    job.req = (gs_view_req){10e9, 16, res, GS_HW_MAX_VIEWPORT, 2};
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = 1;
    job.terms.subpixel_edges.on = 1;
    job.threads = threads;
    job.terms.po.compute = compute;
    job.terms.po.sweep_direct = direct;
    t0 = now_s();
    if (gs_rcs_run(&job, &rows, &nrows, &tm, &err))
        fail(&err);
    t0 = now_s() - t0;
    free(rows);
    return t0;
}

/* the largest |sigma(a) - sigma(b)| / sigma(b) over the frequencies */
static double max_rel(const double complex *a, const double complex *b, const double *freqs)
{
    double w = 0;
    size_t f;
    for (f = 0; f < NF; f++) {
        double sb = sigma_of(b[f], freqs[f]), r = fabs(sigma_of(a[f], freqs[f]) - sb) / sb;
        w = r > w ? r : w;
    }
    return w;
}

/*
 * Each path is timed in its own block of repetitions (C, then the model terms, then OpenCL), not
 * interleaved: timed alternately, on this 2-core machine, the C sweep of the almond at 8
 * frequencies took 14 ms against 7.5 ms alone and the OpenCL sweep at 256 15-18 ms against 8 ms
 * alone (probably PoCL's worker threads, which go on spinning a while after a launch, and the
 * caches each path leaves to the other).
 */
static void run_case(const char *name, const gs_mesh *m, int res, double theta, double phi, gs_cl *cl)
{
    gs_machine mach;
    gs_view v;
    gs_view_req req = {10e9, 16, res, GS_HW_MAX_VIEWPORT, 2};
    gs_frame fb = {0};
    gs_po_frame pf;
    gs_rim rim;
    gs_edgefix ef;
    gs_err err;
    double tr[REPS], td[REPS], t1[REPS], ts1[REPS], ts[REPS], td256[REPS_DIRECT], tm[REPS];
    double freqs[NF], f0 = 6e9, df = 4e9 / (NF - 1), f1 = 10e9, maxdb = 0;
    double complex idir[NF], isw[NF], i1, is1, imod[NF], icl[NF], icld[NF];
    double tcl[REPS], tcld[REPS_DIRECT], trt[REPS], tdt[REPS];
    int capped, r, th = gs_default_threads();
    size_t f;
    gs_machine_default(&mach);
    gs_po_frame_init(&pf);
    gs_rim_init(&rim);
    gs_edgefix_init(&ef);
    for (f = 0; f < NF; f++)
        freqs[f] = f0 + (double)f * df;
    if (gs_view_fit(&v, m, theta * GS_PI / 180, phi * GS_PI / 180, &req, &capped, &err))
        fail(&err);
    for (r = 0; r < REPS; r++) {
        double a = now_s(), b, c, d, e, g;
        if (gs_render_fast(&mach, m, &v, &fb, NULL, &err))
            fail(&err);
        b = now_s();
        if (gs_po_frame_decode(&pf, &fb, &v, 1, &err))
            fail(&err);
        c = now_s();
        gs_po_integral(&pf, GS_QUAD_SINC, &f1, 1, &i1);
        d = now_s();
        if (gs_po_integral_sweep(&pf, GS_QUAD_SINC, f1, 0, 1, &is1, &err))
            fail(&err);
        e = now_s();
        if (gs_po_integral_sweep(&pf, GS_QUAD_SINC, f0, df, NF, isw, &err))
            fail(&err);
        g = now_s();
        tr[r] = b - a;
        td[r] = c - b;
        t1[r] = d - c;
        ts1[r] = e - d;
        ts[r] = g - e;
    }
    for (r = 0; r < REPS_DIRECT; r++) {
        double h = now_s();
        gs_po_integral(&pf, GS_QUAD_SINC, freqs, NF, idir);
        td256[r] = now_s() - h;
    }
    /* render and decode on all the threads (as gs_rcs_run with fewer aspects than threads) */
    for (r = 0; r < REPS; r++) {
        double a = now_s(), b;
        if (gs_render_fast_mt(&mach, m, &v, &fb, NULL, th, &err))
            fail(&err);
        b = now_s();
        if (gs_po_frame_decode_mt(&pf, &fb, &v, 1, th, &err))
            fail(&err);
        trt[r] = b - a;
        tdt[r] = now_s() - b;
    }
    for (r = 0; r < REPS; r++) {
        double h = now_s();
        if (gs_rim_extract(&rim, m, &v, &fb, &err) || gs_edgefix_extract(&ef, m, &v, &fb, &err))
            fail(&err);
        memset(imod, 0, sizeof imod);
        gs_rim_integral(&rim, freqs, NF, imod);
        gs_edgefix_integral(&ef, freqs, NF, imod);
        tm[r] = now_s() - h;
    }
    if (cl) {
        /* warm-up: PoCL compiles each kernel for a launch size on its first launch */
        if (gs_po_integral_sweep_cl(cl, &pf, GS_QUAD_SINC, f0, df, NF, icl, &err) ||
            gs_po_integral_cl(cl, &pf, GS_QUAD_SINC, freqs, NF, icld, &err))
            fail(&err);
        for (r = 0; r < REPS; r++) {
            double h = now_s();
            if (gs_po_integral_sweep_cl(cl, &pf, GS_QUAD_SINC, f0, df, NF, icl, &err))
                fail(&err);
            tcl[r] = now_s() - h;
        }
        for (r = 0; r < REPS_DIRECT; r++) {
            double h = now_s();
            if (gs_po_integral_cl(cl, &pf, GS_QUAD_SINC, freqs, NF, icld, &err))
                fail(&err);
            tcld[r] = now_s() - h;
        }
    }
    for (f = 0; f < NF; f++) {
        double dd = fabs(db_of(isw[f], freqs[f]) - db_of(idir[f], freqs[f]));
        if (dd > maxdb)
            maxdb = dd;
    }
    {
        double mr = median(tr, REPS), md = median(td, REPS), m1 = median(t1, REPS), ms1 = median(ts1, REPS);
        double ms = median(ts, REPS), mdir = median(td256, REPS_DIRECT), mm = median(tm, REPS);
        double base = mr + md + m1, per = mr + md, mrt = median(trt, REPS), mdt = median(tdt, REPS);
        double mcl = cl ? median(tcl, REPS) : 0, mcld = cl ? median(tcld, REPS_DIRECT) : 0;
        double tp_d1 = NF / (per + mdir), tp_s1 = NF / (per + ms), tp_dall, tp_sall;
        double tp_cld = 0, tp_cls = 0, tp_clrun_s1 = 0, tp_clrun_sall = 0, tp_clrun_d1 = 0, tp_one1, tp_oneall;
        printf("bench_sweep case=%s res=%d width=%d height=%d tris=%zu covered=%zu nfreq=%d render_ms=%.3f decode_ms=%.3f "
               "direct1_ms=%.3f direct_ms=%.3f sweep1_ms=%.3f sweep_ms=%.3f model_ms=%.3f ratio_direct=%.2f "
               "ratio_sweep=%.2f max_db_diff=%.2e\n",
               name, res, v.width, v.height, m->nfaces, pf.n, NF, mr * 1e3, md * 1e3, m1 * 1e3, mdir * 1e3, ms1 * 1e3,
               ms * 1e3, mm * 1e3, (mr + md + mdir) / base, (mr + md + ms) / base, maxdb);
        (void)is1;
        tp_sall = NASP_RUN * NF / rcs_run_s(m, res, theta, phi, th, GS_COMPUTE_C, 0, NASP_RUN);
        tp_dall = NASP_RUN * NF / rcs_run_s(m, res, theta, phi, th, GS_COMPUTE_C, 1, NASP_RUN);
        {
            /* one aspect through gs_rcs_run: its pixel sum on 1 and on all threads */
            double o1[3], oa[3];
            for (r = 0; r < 3; r++) {
                o1[r] = rcs_run_s(m, res, theta, phi, 1, GS_COMPUTE_C, 0, 1);
                oa[r] = rcs_run_s(m, res, theta, phi, th, GS_COMPUTE_C, 0, 1);
            }
            tp_one1 = NF / median(o1, 3);
            tp_oneall = NF / median(oa, 3);
        }
        if (cl) {
            tp_cld = NF / (per + mcld);
            tp_cls = NF / (per + mcl);
            tp_clrun_s1 = NASP_RUN * NF / rcs_run_s(m, res, theta, phi, 1, GS_COMPUTE_OPENCL, 0, NASP_RUN);
            tp_clrun_sall = NASP_RUN * NF / rcs_run_s(m, res, theta, phi, th, GS_COMPUTE_OPENCL, 0, NASP_RUN);
            tp_clrun_d1 = NASP_RUN * NF / rcs_run_s(m, res, theta, phi, 1, GS_COMPUTE_OPENCL, 1, NASP_RUN);
        }
        printf("bench_sweep_tp case=%s nfreq=%d threads=%d c1_direct=%.0f c1_sweep=%.0f call_direct=%.0f call_sweep=%.0f "
               "cl_direct=%.0f cl_sweep=%.0f clrun1_direct=%.0f clrun1_sweep=%.0f clrun_all_sweep=%.0f "
               "tp_ratio_direct=%.2f tp_ratio_sweep=%.2f one_aspect_run1=%.0f one_aspect_run_all=%.0f\n",
               name, NF, th, tp_d1, tp_s1, tp_dall, tp_sall, tp_cld, tp_cls, tp_clrun_d1, tp_clrun_s1, tp_clrun_sall,
               cl ? tp_cld / tp_d1 : 0, cl ? tp_cls / tp_s1 : 0, tp_one1, tp_oneall);
        printf("bench_sweep_host case=%s threads=%d render_ms=%.2f decode_ms=%.2f render_mt_ms=%.2f decode_mt_ms=%.2f "
               "cl_sweep_hostmt=%.0f cl_direct_hostmt=%.0f tp_ratio_sweep_hostmt=%.2f\n",
               name, th, mr * 1e3, md * 1e3, mrt * 1e3, mdt * 1e3, cl ? NF / (mrt + mdt + mcl) : 0,
               cl ? NF / (mrt + mdt + mcld) : 0, cl ? NF / (mrt + mdt + mcl) / tp_s1 : 0);
        printf("bench_sweep_sums case=%s c1_direct_ms=%.1f cl_direct_ms=%.1f sum_ratio_direct=%.2f c1_sweep_ms=%.2f "
               "cl_sweep_ms=%.2f sum_ratio_sweep=%.2f c1_direct_over_cl_sweep=%.1f cl_max_rel_direct=%.2e "
               "cl_max_rel_sweep=%.2e\n",
               name, mdir * 1e3, mcld * 1e3, cl ? mdir / mcld : 0, ms * 1e3, mcl * 1e3, cl ? ms / mcl : 0,
               cl ? mdir / mcl : 0, cl ? max_rel(icld, idir, freqs) : 0, cl ? max_rel(icl, idir, freqs) : 0);
        printf("bench_sweep_frac case=%s path=c_sweep render=%.3f readback=0 sums=%.3f\n", name, per / (per + ms),
               ms / (per + ms));
        if (cl) {
            printf("bench_sweep_frac case=%s path=cl_sweep render=%.3f readback=0 sums=%.3f\n", name, per / (per + mcl),
                   mcl / (per + mcl));
            printf("bench_sweep_frac case=%s path=cl_direct render=%.3f readback=0 sums=%.3f\n", name,
                   per / (per + mcld), mcld / (per + mcld));
        }
    }
    gs_po_frame_release(&pf);
    gs_rim_release(&rim);
    gs_edgefix_release(&ef);
    gs_frame_release(&fb);
}

int main(void)
{
    gs_mesh almond, wavy;
    gs_err err;
    gs_cl *cl = NULL;
    gs_mesh_init(&almond);
    if (gs_target_build("almond", GS_C0 / 10e9 * GS_DEFAULT_CHORD_WAVELENGTHS, &almond, &err))
        fail(&err);
    printf("# median of %d repetitions (%d for the direct 256-frequency sum); one aspect, 256 frequencies 6..10 GHz "
           "vs one at 10 GHz; sinc quadrature; render + decode + pixel sums\n",
           REPS, REPS_DIRECT);
    printf("# C sweep kernels: %s\n", gs_po_sweep_isa());
    if (gs_cl_open(&cl, &err) == GS_OK)
        printf("# OpenCL device: %s (%s)\n", gs_cl_device_name(cl), gs_cl_fp64(cl) ? "double" : "float");
    else
        printf("# no OpenCL: %s\n", err.msg);
    run_case("almond", &almond, 1024, 90, 30, cl);
    if (bench_wavy_mesh(&wavy))
        fail(&(gs_err){"out of memory"});
    run_case("mesh100k", &wavy, 1024, 20, 30, cl);
    gs_cl_close(cl);
    gs_mesh_release(&almond);
    gs_mesh_release(&wavy);
    return 0;
}
