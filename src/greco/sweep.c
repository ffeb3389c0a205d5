/*
 * Sweeps over aspect and frequency: one frame per aspect, every frequency summed from it.
 */
#include "grecosim/greco.h"
#include "grecosim/curvature.h"
#include "grecosim/mec.h"
#include "grecosim/po_cl.h"
#include "grecosim/sbr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <pthread.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

gs_status gs_sweep_parse(const char *text, const char *what, gs_sweep *sw, gs_err *err)
{
    char buf[256], *parts[3];
    int np = 0;
    double v[3];
    char *s, *c;
    int i;

    if (!text || !*text)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty value", what);
    if (strlen(text) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "%s: value too long", what);
    strcpy(buf, text);
    s = buf;
    parts[np++] = s;
    for (c = s; *c; c++) {
        if (*c == ':') {
            if (np == 3)
                return gs_err_set(err, GS_ERR_ARG, "%s '%s': expected START:STOP:STEP or one value", what, text);
            *c = 0;
            parts[np++] = c + 1;
        }
    }
    if (np == 2)
        return gs_err_set(err, GS_ERR_ARG, "%s '%s': expected START:STOP:STEP or one value", what, text);
    for (i = 0; i < np; i++)
        if (gs_parse_double(parts[i], &v[i]))
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': '%s' is not a finite number", what, text, parts[i]);
    if (np == 1) {
        sw->start = sw->stop = v[0];
        sw->step = 0;
        sw->n = 1;
        return GS_OK;
    }
    sw->start = v[0];
    sw->stop = v[1];
    sw->step = v[2];
    if (v[0] == v[1]) {
        sw->n = 1;
        return GS_OK;
    }
    if (v[2] == 0 || (v[1] - v[0]) / v[2] < 0)
        return gs_err_set(err, GS_ERR_ARG, "%s '%s': the step must be non-zero and point from START to STOP", what, text);
    {
        double n = floor((v[1] - v[0]) / v[2] * (1.0 + 1e-12) + 1e-9) + 1.0;
        if (n > GS_SWEEP_MAX)
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': %.0f values is more than %d", what, text, n, GS_SWEEP_MAX);
        sw->n = (size_t)n;
    }
    return GS_OK;
}

double gs_sweep_value(const gs_sweep *sw, size_t i)
{
    if (sw->n <= 1)
        return sw->start;
    if (i == sw->n - 1 && fabs(sw->start + i * sw->step - sw->stop) < 1e-9 * fabs(sw->step))
        return sw->stop;
    return sw->start + (double)i * sw->step;
}

double gs_sweep_max(const gs_sweep *sw)
{
    double a = gs_sweep_value(sw, 0), b = gs_sweep_value(sw, sw->n - 1);
    return a > b ? a : b;
}

/* One worker's buffers and results; aspects are taken in turn from a shared counter, and each
 * aspect's rows go to their own place, so any number of workers gives the rows of one. */
typedef struct rcs_worker {
    struct rcs_shared *sh;
    gs_frame fb;
    gs_po_frame pf;
    gs_rim rim;
    gs_edgefix ef;
    gs_mec mec;            /* edge currents (job->edge_mode): this worker's pieces */
    gs_mec2 mec2;          /* double diffraction across flat faces (GS_EDGES_MEC) */
    double complex *emec;  /* 3 nf: the edge term's S_VV, S_HH, S_HV per frequency */
    double complex *ipo;
    gs_cl *cl;         /* this worker's OpenCL context (GS_COMPUTE_OPENCL), opened on first use */
    gs_sbr sbr;        /* multiple reflections: this worker's ray contributions (bounces >= 2) */
    gs_po_mat *mat;    /* materials: this worker's polarimetric sum, opened on first use */
    gs_rcs_times tm;
    gs_status st;
    gs_err err;
} rcs_worker;

typedef struct rcs_shared {
    const gs_rcs_job *job;
    gs_renderer_fn render;
    const double *freqs;
    size_t nf, naspect;
    gs_view_req req;
    int sum_threads;       /* threads for each aspect's fast render and C pixel sum: threads / workers
                              (fewer aspects than threads) */
    gs_rcs_row *rows;
    gs_tracer *tracer;     /* multiple reflections (bounces >= 2): shared, read-only */
    pthread_mutex_t lock;  /* guards next, done, stop and the progress callback */
    size_t next, done;
    int stop;
    int mat_on;            /* materials: some face is not PEC (the polarimetric sum) */
} rcs_shared;

/* The whole chain for aspect a: view, frame, decode, model terms, sums, rows. */
static gs_status rcs_aspect(rcs_worker *w, size_t a)
{
    rcs_shared *sh = w->sh;
    const gs_rcs_job *job = sh->job;
    size_t np = job->phi_deg.n, f, nf = sh->nf;
    double th = gs_sweep_value(&job->theta_deg, a / np), ph = gs_sweep_value(&job->phi_deg, a % np);
    int model = job->quad == GS_QUAD_SINC;
    gs_view v;
    gs_render_stats rs;
    int capped = 0;
    double t0, t1, t2, t3, ppw, trace_dt = 0;
    gs_status st;
    gs_rcs_row *rows = sh->rows + a * nf;
    gs_go_est go; /* GO check */

    st = gs_view_fit(&v, job->mesh, th * GS_PI / 180.0, ph * GS_PI / 180.0, &sh->req, &capped, &w->err);
    if (st)
        return st;
    w->tm.capped |= capped;
    if (v.width > w->tm.max_width)
        w->tm.max_width = v.width;
    if (v.height > w->tm.max_height)
        w->tm.max_height = v.height;
    ppw = GS_C0 / sh->req.freq_hz / v.pixel_m;
    if (ppw < w->tm.min_ppw)
        w->tm.min_ppw = ppw;
    t0 = now_s();
    /* spare threads (fewer aspects than threads): the fast renderer in bands (the same frame) */
    st = sh->render == gs_render_fast && sh->sum_threads > 1
             ? gs_render_fast_mt(job->machine, job->mesh, &v, &w->fb, &rs, sh->sum_threads, &w->err)
             : sh->render(job->machine, job->mesh, &v, &w->fb, &rs, &w->err);
    if (st)
        return st;
    w->tm.sim_cycles += rs.sim_cycles;
    w->tm.sim_frame_s += rs.sim_frame_s;
    t1 = now_s();
    st = gs_po_frame_decode_mt(&w->pf, &w->fb, &v, job->silhouette && model, sh->sum_threads, &w->err);
    if (!st && job->silhouette && model)
        st = gs_rim_extract(&w->rim, job->mesh, &v, &w->fb, &w->err);
    if (!st && job->edges && model)
        st = gs_edgefix_extract(&w->ef, job->mesh, &v, &w->fb, &w->err);
    if (st)
        return st;
    t2 = now_s();
    if (sh->mat_on) {
        /* materials: the polarimetric sum after the rows replaces the PEC pixel sum */
        memset(w->ipo, 0, nf * sizeof *w->ipo);
    } else if (job->compute == GS_COMPUTE_OPENCL) {
        if (!w->cl) {
            /* platform and device discovery is not safe to run in two threads at once */
            pthread_mutex_lock(&sh->lock);
            st = gs_cl_open(&w->cl, &w->err);
            pthread_mutex_unlock(&sh->lock);
            if (st)
                return st;
        }
        if (!job->sweep_direct && nf >= 4) {
            /* a uniform sweep: the recurrences of gs_po_integral_sweep on the device */
            if ((st = gs_po_integral_sweep_cl(w->cl, &w->pf, job->quad, job->freq_hz.start, job->freq_hz.step, nf,
                                              w->ipo, &w->err)))
                return st;
        } else if ((st = gs_po_integral_cl(w->cl, &w->pf, job->quad, sh->freqs, nf, w->ipo, &w->err))) {
            return st;
        }
    } else if (!job->sweep_direct && nf >= 4) {
        /* a uniform sweep: the phase and sinc recurrences (within 1e-10 dB of the direct sum) */
        if ((st = gs_po_integral_sweep_mt(&w->pf, job->quad, job->freq_hz.start, job->freq_hz.step, nf, w->ipo,
                                          sh->sum_threads, &w->err)))
            return st;
    } else {
        gs_po_integral_mt(&w->pf, job->quad, sh->freqs, nf, w->ipo, sh->sum_threads);
    }
    /* ---- GO check: pi |R1 R2| at the frame's specular points (curvature.c) ---- */
    go.go_m2 = NAN;
    go.kind = GS_GO_NONE;
    if (job->go_check && (st = gs_go_estimate(&w->fb, &v, &go, &w->err)))
        return st;
    /* ---- end GO check ---- */
    if (job->silhouette && model)
        gs_rim_integral(&w->rim, sh->freqs, nf, w->ipo);
    if (job->edges && model)
        gs_edgefix_integral(&w->ef, sh->freqs, nf, w->ipo);
    for (f = 0; f < nf; f++) {
        memset(&rows[f], 0, sizeof rows[f]); /* padding too: rows compare bytewise */
        rows[f].theta_deg = th;
        rows[f].phi_deg = ph;
        rows[f].freq_hz = sh->freqs[f];
        gs_po_smatrix_pec(w->ipo[f], sh->freqs[f], &rows[f].S);
        rows[f].go_m2 = go.go_m2;
        rows[f].go_kind = (int)go.kind;
    }
    /* ---- materials (issue 8 section 1): the polarimetric S replaces the PEC one (before any
     * other term is added to the rows) ---- */
    if (sh->mat_on) {
        if (!w->mat && (st = gs_po_mat_open(&w->mat, job->mesh, job->mats, &w->err)))
            return st;
        if ((st = gs_po_mat_aspect(w->mat, job->machine, sh->render, &v, &w->fb, &w->pf, job->quad,
                                   job->silhouette && model ? &w->rim : NULL, job->edges && model ? &w->ef : NULL,
                                   sh->freqs, nf, rows, &w->err)))
            return st;
        gs_po_mat_id_stats(w->mat, &rs); /* the ID pass is a second frame on the machine */
        w->tm.sim_cycles += rs.sim_cycles;
        w->tm.sim_frame_s += rs.sim_frame_s;
    }
    /* ---- end materials ---- */
    /* ---- multiple reflections: bounces 2..N added to the rows' S (src/greco/sbr.c) ---- */
    if (job->bounces >= 2) {
        double tt = now_s();
        if ((st = gs_sbr_trace(&w->sbr, sh->tracer, job->mesh, job->mats, &w->fb, &v, job->bounces,
                               GS_C0 / sh->req.freq_hz, job->rays_per_wavelength, &w->err)))
            return st;
        trace_dt = now_s() - tt;
        w->tm.trace_s += trace_dt;
        if (!job->sweep_direct && nf >= 4) {
            /* a uniform sweep: the phase and footprint recurrences */
            if ((st = gs_sbr_add_sweep(&w->sbr, job->freq_hz.start, job->freq_hz.step, nf, rows, &w->err)))
                return st;
        } else {
            for (f = 0; f < nf; f++)
                gs_sbr_add(&w->sbr, sh->freqs[f], &rows[f].S);
        }
    }
    /* ---- end multiple reflections ---- */
    /* ---- edge diffraction (issue 8 section 2): equivalent edge currents, added coherently ---- */
    if (job->edge_mode == GS_EDGES_MEC || job->edge_mode == GS_EDGES_BITMAP) {
        st = job->edge_mode == GS_EDGES_MEC ? gs_mec_extract(&w->mec, job->mesh, &v, &w->fb, sh->req.freq_hz, &w->err)
                                            : gs_mec_extract_bitmap(&w->mec, &v, &w->fb, &w->err);
        if (st)
            return st;
        memset(w->emec, 0, 3 * nf * sizeof *w->emec);
        gs_mec_integral(&w->mec, sh->freqs, nf, w->emec);
        if (job->edge_mode == GS_EDGES_MEC && !job->edge_first_order) {
            if ((st = gs_mec2_extract(&w->mec2, job->mesh, job->mats, &v, &w->fb, sh->req.freq_hz, &w->err)))
                return st;
            gs_mec2_integral(&w->mec2, sh->freqs, nf, w->emec);
        }
        for (f = 0; f < nf; f++) {
            rows[f].S.s[GS_POL_VV] += w->emec[3 * f];
            rows[f].S.s[GS_POL_HH] += w->emec[3 * f + 1];
            rows[f].S.s[GS_POL_HV] += w->emec[3 * f + 2];
            rows[f].S.s[GS_POL_VH] += w->emec[3 * f + 2];
        }
    }
    /* ---- end edge diffraction ---- */
    t3 = now_s();
    w->tm.render_s += t1 - t0;
    w->tm.decode_s += t2 - t1;
    w->tm.sum_s += t3 - t2 - trace_dt;
    return GS_OK;
}

static void *rcs_work(void *arg)
{
    rcs_worker *w = arg;
    rcs_shared *sh = w->sh;
    for (;;) {
        size_t a;
        pthread_mutex_lock(&sh->lock);
        if (sh->stop || sh->next >= sh->naspect) {
            pthread_mutex_unlock(&sh->lock);
            break;
        }
        a = sh->next++;
        pthread_mutex_unlock(&sh->lock);
        w->st = rcs_aspect(w, a);
        pthread_mutex_lock(&sh->lock);
        if (w->st)
            sh->stop = 1;
        else if (sh->job->progress)
            sh->job->progress(++sh->done, sh->naspect, sh->job->progress_ud);
        pthread_mutex_unlock(&sh->lock);
        if (w->st)
            break;
    }
    return NULL;
}

int gs_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > GS_MAX_THREADS ? GS_MAX_THREADS : (int)n;
}

gs_status gs_rcs_run(const gs_rcs_job *job, gs_rcs_row **rows_out, size_t *nrows_out, gs_rcs_times *times,
                     gs_err *err)
{
    rcs_shared sh;
    rcs_worker *w = NULL;
    pthread_t tid[GS_MAX_THREADS];
    size_t nf = job->freq_hz.n, naspect = job->theta_deg.n * job->phi_deg.n, f;
    double *freqs = NULL;
    gs_status st = GS_OK;
    gs_rcs_times tm = {0};
    int nthr = job->threads > 0 ? job->threads : 1, t, started = 0, locked = 0;

    *rows_out = NULL;
    *nrows_out = 0;
    tm.min_ppw = INFINITY;
    memset(&sh, 0, sizeof sh);
    if (naspect == 0 || nf == 0 || naspect > (size_t)GS_SWEEP_MAX / nf)
        return gs_err_set(err, GS_ERR_ARG, "sweep: %zu aspects x %zu frequencies is too many", naspect, nf);
    if (job->edge_mode != GS_EDGES_NONE && job->edge_mode != GS_EDGES_MEC && job->edge_mode != GS_EDGES_BITMAP)
        return gs_err_set(err, GS_ERR_ARG, "sweep: unknown edge mode %d", job->edge_mode);
    if (nthr > GS_MAX_THREADS)
        nthr = GS_MAX_THREADS;
    /* fewer aspects than threads: one worker per aspect, the rest of the threads in each aspect's
     * C pixel sum (bit-identical for any split) */
    sh.sum_threads = 1;
    if ((size_t)nthr > naspect) {
        sh.sum_threads = nthr / (int)naspect;
        nthr = (int)naspect;
    }
    sh.job = job;
    sh.render = job->render ? job->render : gs_render_fast;
    sh.nf = nf;
    sh.naspect = naspect;
    sh.req = job->req;
    sh.rows = malloc(naspect * nf * sizeof *sh.rows);
    freqs = malloc(nf * sizeof *freqs);
    w = calloc((size_t)nthr, sizeof *w);
    if (!sh.rows || !freqs || !w) {
        st = gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
        goto done;
    }
    for (f = 0; f < nf; f++) {
        freqs[f] = gs_sweep_value(&job->freq_hz, f);
        if (!(freqs[f] > 0)) {
            st = gs_err_set(err, GS_ERR_ARG, "--freq: frequency %g Hz is not positive", freqs[f]);
            goto done;
        }
    }
    sh.freqs = freqs;
    sh.req.freq_hz = gs_sweep_max(&job->freq_hz);
    /* ---- multiple reflections: one tracer for every worker ---- */
    if (job->bounces > GS_SBR_MAX_BOUNCES) {
        st = gs_err_set(err, GS_ERR_ARG, "--bounces: %d is more than %d", job->bounces, GS_SBR_MAX_BOUNCES);
        goto done;
    }
    if (job->bounces >= 2 && (st = gs_tracer_open(&sh.tracer, job->mesh, (gs_tracer_kind)job->tracer, err)))
        goto done;
    /* ---- end multiple reflections ---- */
    /* ---- materials ---- */
    sh.mat_on = gs_materials_active(job->mesh, job->mats);
    if (sh.mat_on && job->compute == GS_COMPUTE_OPENCL) {
        st = gs_err_set(err, GS_ERR_ARG, "--compute opencl: non-PEC materials are summed in C only (use --compute c)");
        goto done;
    }
    /* ---- end materials ---- */
    for (t = 0; t < nthr; t++) {
        w[t].sh = &sh;
        gs_po_frame_init(&w[t].pf);
        gs_rim_init(&w[t].rim);
        gs_edgefix_init(&w[t].ef);
        gs_sbr_init(&w[t].sbr);
        gs_mec_init(&w[t].mec);
        gs_mec2_init(&w[t].mec2);
        w[t].tm.min_ppw = INFINITY;
        w[t].ipo = malloc(nf * sizeof *w[t].ipo);
        w[t].emec = malloc(3 * nf * sizeof *w[t].emec);
        if (!w[t].ipo || !w[t].emec) {
            st = gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
            nthr = t + 1;
            goto done;
        }
    }
    if (pthread_mutex_init(&sh.lock, NULL) != 0) {
        st = gs_err_set(err, GS_ERR_INTERNAL, "sweep: cannot create a mutex");
        goto done;
    }
    locked = 1;
    /* this thread is worker 0; the others run beside it */
    for (t = 1; t < nthr; t++) {
        if (pthread_create(&tid[t], NULL, rcs_work, &w[t]) != 0)
            break;
        started = t;
    }
    rcs_work(&w[0]);
    for (t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    for (t = 0; t < nthr; t++) {
        if (w[t].st && !st) {
            st = w[t].st;
            gs_err_set(err, st, "%s", w[t].err.msg);
        }
        tm.render_s += w[t].tm.render_s;
        tm.decode_s += w[t].tm.decode_s;
        tm.sum_s += w[t].tm.sum_s;
        tm.capped |= w[t].tm.capped;
        tm.sim_cycles += w[t].tm.sim_cycles;
        tm.sim_frame_s += w[t].tm.sim_frame_s;
        tm.trace_s += w[t].tm.trace_s;
        if (w[t].tm.min_ppw < tm.min_ppw)
            tm.min_ppw = w[t].tm.min_ppw;
        if (w[t].tm.max_width > tm.max_width)
            tm.max_width = w[t].tm.max_width;
        if (w[t].tm.max_height > tm.max_height)
            tm.max_height = w[t].tm.max_height;
    }
    if (!st) {
        *rows_out = sh.rows;
        *nrows_out = naspect * nf;
        sh.rows = NULL;
    }
done:
    if (times)
        *times = tm;
    if (locked)
        pthread_mutex_destroy(&sh.lock);
    if (w)
        for (t = 0; t < nthr; t++) {
            free(w[t].ipo);
            free(w[t].emec);
            gs_mec_release(&w[t].mec);
            gs_mec2_release(&w[t].mec2);
            if (w[t].cl)
                gs_cl_close(w[t].cl);
            gs_po_mat_close(w[t].mat);
            gs_po_frame_release(&w[t].pf);
            gs_rim_release(&w[t].rim);
            gs_edgefix_release(&w[t].ef);
            gs_sbr_release(&w[t].sbr);
            gs_frame_release(&w[t].fb);
        }
    free(w);
    gs_tracer_close(sh.tracer);
    free(sh.rows);
    free(freqs);
    return st;
}
