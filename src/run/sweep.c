/*
 * Sweeps over aspect and frequency (include/grecosim/run.h): one frame per aspect, every
 * frequency summed from it by the GRECO aspect pipeline (include/grecosim/aspect.h).
 */
#include "grecosim/run.h"

#include "grecosim/bistatic.h"
#include "grecosim/bvh.h"
#include "grecosim/sbr.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static gs_status sweep_parse(const char *text, const char *what, int (*num)(const char *, double *), gs_sweep *sw,
                             gs_err *err)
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
        if (num(parts[i], &v[i]))
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': '%s' is not a finite %s", what, text, parts[i],
                              num == gs_parse_freq ? "frequency (Hz, or a number with kHz, MHz, GHz)" : "number");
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

gs_status gs_sweep_parse(const char *text, const char *what, gs_sweep *sw, gs_err *err)
{
    return sweep_parse(text, what, gs_parse_double, sw, err);
}

gs_status gs_sweep_parse_freq(const char *text, const char *what, gs_sweep *sw, gs_err *err)
{
    return sweep_parse(text, what, gs_parse_freq, sw, err);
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

gs_sweep gs_sweep_point(double v)
{
    gs_sweep s;
    s.start = s.stop = v;
    s.step = 0;
    s.n = 1;
    return s;
}

void gs_rcs_job_init(gs_rcs_job *job, const gs_mesh *mesh, const gs_machine *machine)
{
    memset(job, 0, sizeof *job);
    job->magic = GS_RCS_JOB_MAGIC;
    job->mesh = mesh;
    job->machine = machine;
    job->render = gs_render_fast;
    job->theta_deg = gs_sweep_point(0);
    job->phi_deg = gs_sweep_point(0);
    job->freq_hz.n = 0; /* must be set */
    job->req.ppw = 16;
    job->req.res = 0;
    job->req.max_res = 4096;
    job->req.margin_px = 2;
    gs_aspect_opts_init(&job->terms);
    job->threads = gs_default_threads();
    job->part_count = 1;
    job->part_chunk = 1;
    job->bistatic = 0;
    job->rx_ref = GS_RX_ABSOLUTE;
    job->rx_theta_deg = gs_sweep_point(0);
    job->rx_phi_deg = gs_sweep_point(0);
}

int gs_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > GS_MAX_THREADS ? GS_MAX_THREADS : (int)n;
}

int gs_rcs_warnings(const gs_aspect_measures *m, void (*say)(const char *text, void *ud), void *ud)
{
    int i, n = 0;
    char buf[256];
    for (i = 0; i < GS_WARN_COUNT; i++)
        if (m->warnings & (1u << i)) {
            gs_warn_describe(i, gs_aspect_measures_value(m, i), buf, sizeof buf);
            say(buf, ud);
            n++;
        }
    return n;
}

/* ---- one evaluator: the frames and the chain of one thread ---- */

struct gs_eval {
    const gs_rcs_job *job;
    gs_renderer_fn render;
    gs_aspect *chain;
    gs_frame fb;
    gs_idpass ip;              /* the material ID pass (when the chain wants it) */
    int16_t *id_class;         /* per pixel of fb: the class from ip */
    size_t id_cap;
    gs_view v;
    gs_frame fb_rx;            /* bistatic: the receiver's frame and view */
    gs_view v_rx;
    double *freqs;             /* the job's frequencies */
    gs_aspect_in in;
    int render_threads;        /* threads for the fast renderer's bands and the frame-wide sums */
    int skip_normal;           /* gs_rcs_run: the GRECO frame may be left out where the chain does not
                                  want it (gs_eval keeps it: gs_eval_frame shows it) */
};

static gs_status eval_open(gs_eval *e, const gs_rcs_job *job, const double *freqs, const gs_tracer *tracer,
                           int threads, gs_err *err)
{
    memset(e, 0, sizeof *e);
    e->job = job;
    e->render = job->render ? job->render : gs_render_fast;
    e->render_threads = threads;
    gs_idpass_init(&e->ip);
    e->in.freq_hz = freqs;
    e->in.nfreq = job->freq_hz.n;
    e->in.uniform = job->freq_hz.n > 1;
    e->in.f0_hz = job->freq_hz.start;
    e->in.df_hz = job->freq_hz.step;
    e->in.freq_max_hz = gs_sweep_max(&job->freq_hz);
    e->in.threads = threads;
    return gs_aspect_open(&e->chain, job->mesh, &job->terms, tracer, err);
}

static void eval_release(gs_eval *e)
{
    gs_aspect_close(e->chain);
    gs_frame_release(&e->fb);
    gs_frame_release(&e->fb_rx);
    gs_idpass_release(&e->ip);
    free(e->id_class);
}

/* Render v into fb, counting the simulated cycles into tm. */
static gs_status render_frame(gs_eval *e, const gs_view *v, gs_frame *fb, gs_rcs_times *tm, gs_err *err)
{
    const gs_rcs_job *job = e->job;
    gs_render_stats rs;
    gs_status st;
    memset(&rs, 0, sizeof rs);
    /* spare threads (fewer aspects than threads): the fast renderer in bands (the same frame) */
    st = e->render == gs_render_fast && e->render_threads > 1
             ? gs_render_fast_mt(job->machine, job->mesh, v, fb, &rs, e->render_threads, err)
             : e->render(job->machine, job->mesh, v, fb, &rs, err);
    if (st)
        return st;
    tm->sim_cycles += rs.sim_cycles;
    tm->sim_frame_s += rs.sim_frame_s;
    return GS_OK;
}

/* Fit, render the frames the chain wants, evaluate. */
static gs_status eval_frames(gs_eval *e, double th, double ph, const double *rx, const gs_view_req *req,
                             gs_rcs_row *rows, gs_rcs_times *tm, gs_aspect_out *out, gs_err *err)
{
    const gs_rcs_job *job = e->job;
    double t0, ppw;
    int capped = 0, faces, normal;
    unsigned wanted;
    gs_status st;

    if ((st = gs_view_fit(&e->v, job->mesh, th * GS_PI / 180.0, ph * GS_PI / 180.0, req, &capped, err)))
        return st;
    tm->capped |= capped;
    if (e->v.width > tm->max_width)
        tm->max_width = e->v.width;
    if (e->v.height > tm->max_height)
        tm->max_height = e->v.height;
    ppw = GS_C0 / req->freq_hz / e->v.pixel_m;
    if (ppw < tm->min_ppw)
        tm->min_ppw = ppw;
    t0 = now_s();
    wanted = gs_aspect_frames_wanted(e->chain);
    faces = (wanted & GS_FRAME_FACES) && gs_idpass_face_renderer(e->render) &&
            job->mesh->nfaces <= gs_render_face_capacity(job->machine);
    /* (beyond the capacity the chain gets no face-ID frame: --facets auto sums by pixels) */
    normal = !faces || (wanted & GS_FRAME_NORMAL) || !e->skip_normal;
    if (normal && (st = render_frame(e, &e->v, &e->fb, tm, err)))
        return st;
    /* bistatic: the receiver's frame (visibility), with the same request */
    e->in.bistatic = rx != NULL;
    if (rx) {
        int cap_r = 0;
        if ((st = gs_view_fit(&e->v_rx, job->mesh, rx[0] * GS_PI / 180.0, rx[1] * GS_PI / 180.0, req, &cap_r, err)) ||
            (st = render_frame(e, &e->v_rx, &e->fb_rx, tm, err)))
            return st;
        tm->capped |= cap_r;
        e->in.rx_theta_deg = rx[0];
        e->in.rx_phi_deg = rx[1];
        e->in.v_rx = &e->v_rx;
        e->in.fb_rx = &e->fb_rx;
    }
    e->in.id_class = NULL;
    e->in.face_id = NULL;
    e->in.fb = &e->fb;
    if (faces) {
        /* the face-ID frame: the same geometry in the machine's colour-index mode */
        if ((st = gs_idpass_render_faces(&e->ip, job->machine, job->mesh, &e->v, gs_idpass_face_renderer(e->render),
                                         e->render_threads, err)))
            return st;
        if (normal && (e->ip.ffb.width != e->fb.width || e->ip.ffb.height != e->fb.height))
            return gs_err_set(err, GS_ERR_INTERNAL, "face-ID frame: %dx%d, GRECO frame %dx%d", e->ip.ffb.width,
                              e->ip.ffb.height, e->fb.width, e->fb.height);
        e->in.face_id = e->ip.face;
        if (!normal)
            e->in.fb = &e->ip.ffb; /* its depth codes are the GRECO frame's, bit for bit; no term reads colours */
        tm->sim_cycles += e->ip.fstats.sim_cycles;
        tm->sim_frame_s += e->ip.fstats.sim_frame_s;
    }
    if (gs_aspect_frames_wanted(e->chain) & GS_FRAME_ID) {
        /* the material ID pass: a second frame on the machine */
        const uint16_t *fc;
        int nclass;
        size_t npx = (size_t)e->fb.width * (size_t)e->fb.height;
        gs_aspect_id_classes(e->chain, &fc, &nclass);
        if ((st = gs_idpass_render(&e->ip, job->machine, job->mesh, fc, nclass, &e->v, e->render, err)))
            return st;
        if (e->ip.fb.width != e->fb.width || e->ip.fb.height != e->fb.height)
            return gs_err_set(err, GS_ERR_INTERNAL, "material ID pass: frame %dx%d, GRECO frame %dx%d", e->ip.fb.width,
                              e->ip.fb.height, e->fb.width, e->fb.height);
        if (npx > e->id_cap) {
            int16_t *p = realloc(e->id_class, npx * sizeof *p);
            if (!p)
                return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory");
            e->id_class = p;
            e->id_cap = npx;
        }
        gs_idpass_classes(&e->ip, e->id_class);
        e->in.id_class = e->id_class;
        tm->sim_cycles += e->ip.stats.sim_cycles;
        tm->sim_frame_s += e->ip.stats.sim_frame_s;
    }
    tm->render_s += now_s() - t0;
    e->in.theta_deg = th;
    e->in.phi_deg = ph;
    e->in.v = &e->v;
    if ((st = gs_aspect_eval(e->chain, &e->in, rows, out, err)))
        return st;
    tm->decode_s += out->times.prepare_s;
    tm->sum_s += out->times.add_s;
    tm->trace_s += out->times.trace_s;
    return GS_OK;
}

/* One aspect: the frames, the chain, and a finer frame where the chain asks for one. */
static gs_status eval_one(gs_eval *e, double th, double ph, const double *rx, const gs_view_req *req0,
                          gs_rcs_row *rows, gs_rcs_times *tm, gs_err *err)
{
    gs_view_req req = *req0;
    gs_aspect_out out;
    gs_status st;
    int margin = req.margin_px < 0 ? 0 : req.margin_px, across;

    req.freq_hz = gs_sweep_max(&e->job->freq_hz);
    if ((st = eval_frames(e, th, ph, rx, &req, rows, tm, &out, err)))
        return st;
    across = (e->v.width > e->v.height ? e->v.width : e->v.height) - 2 * margin;
    if (out.want_res > across && !(req.max_res > 0 && across >= req.max_res - 2 * margin)) {
        size_t f;
        unsigned carry = out.meas.warnings & GS_WARN_PO_RES; /* the first frame's cause stays on the rows */
        gs_aspect_measures_merge(&tm->meas, &out.meas);
        req.res = out.want_res;
        tm->rerendered++;
        if ((st = eval_frames(e, th, ph, rx, &req, rows, tm, &out, err)))
            return st;
        for (f = 0; f < e->in.nfreq; f++)
            rows[f].warnings |= carry;
    }
    gs_aspect_measures_merge(&tm->meas, &out.meas);
    return GS_OK;
}

static void times_init(gs_rcs_times *tm)
{
    memset(tm, 0, sizeof *tm);
    tm->min_ppw = INFINITY;
    gs_aspect_measures_init(&tm->meas);
}

void gs_rcs_times_add(gs_rcs_times *into, const gs_rcs_times *t)
{
    into->render_s += t->render_s;
    into->decode_s += t->decode_s;
    into->sum_s += t->sum_s;
    into->capped |= t->capped;
    into->sim_cycles += t->sim_cycles;
    into->sim_frame_s += t->sim_frame_s;
    into->trace_s += t->trace_s;
    into->rerendered += t->rerendered;
    if (t->min_ppw < into->min_ppw)
        into->min_ppw = t->min_ppw;
    if (t->max_width > into->max_width)
        into->max_width = t->max_width;
    if (t->max_height > into->max_height)
        into->max_height = t->max_height;
    gs_aspect_measures_merge(&into->meas, &t->meas);
}

/* The job's checks and its frequencies (malloc'd into *freqs). */
static gs_status job_check(const gs_rcs_job *job, double **freqs, gs_err *err)
{
    size_t nf = job->freq_hz.n, naspect = job->theta_deg.n * job->phi_deg.n, f;
    if (job->magic == GS_RCS_JOB_MAGIC && job->bistatic) {
        if (job->rx_ref != GS_RX_ABSOLUTE && job->rx_ref != GS_RX_SPECULAR && job->rx_ref != GS_RX_FORWARD)
            return gs_err_set(err, GS_ERR_ARG, "rcs job: unknown receiver reference %d", job->rx_ref);
        if (job->rx_theta_deg.n == 0 || job->rx_phi_deg.n == 0 ||
            job->rx_theta_deg.n * job->rx_phi_deg.n > (size_t)GS_SWEEP_MAX / (naspect ? naspect : 1))
            return gs_err_set(err, GS_ERR_ARG, "sweep: %zu aspects x %zu receivers is too many", naspect,
                              job->rx_theta_deg.n * job->rx_phi_deg.n);
        naspect *= job->rx_theta_deg.n * job->rx_phi_deg.n;
    }
    *freqs = NULL;
    if (job->magic != GS_RCS_JOB_MAGIC)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: not set up by gs_rcs_job_init");
    if (!job->mesh || !job->machine)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: no %s", job->mesh ? "machine" : "mesh");
    if (nf == 0)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: no frequency");
    if (naspect == 0 || naspect > (size_t)GS_SWEEP_MAX / nf)
        return gs_err_set(err, GS_ERR_ARG, "sweep: %zu aspects x %zu frequencies is too many", naspect, nf);
    if (!(*freqs = malloc(nf * sizeof **freqs)))
        return gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
    for (f = 0; f < nf; f++) {
        (*freqs)[f] = gs_sweep_value(&job->freq_hz, f);
        if (!((*freqs)[f] > 0)) {
            gs_err_set(err, GS_ERR_ARG, "--freq: frequency %g Hz is not positive", (*freqs)[f]);
            free(*freqs);
            *freqs = NULL;
            return GS_ERR_ARG;
        }
    }
    return GS_OK;
}

/* The aspects the job selects (aspect_first, part_*), increasing, into *list (malloc'd). */
static gs_status job_aspects(const gs_rcs_job *job, size_t **list, size_t *n, gs_err *err)
{
    size_t all = job->theta_deg.n * job->phi_deg.n * (job->bistatic ? job->rx_theta_deg.n * job->rx_phi_deg.n : 1);
    size_t chunk = job->part_chunk ? job->part_chunk : 1, a, k = 0;
    size_t parts = job->part_count > 0 ? (size_t)job->part_count : 1;
    *list = NULL;
    *n = 0;
    if (job->part_index < 0 || (size_t)job->part_index >= parts)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: part %d of %zu", job->part_index, parts);
    if (job->aspect_first > all)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: first aspect %zu of %zu", job->aspect_first, all);
    if (!(*list = malloc((all - job->aspect_first + 1) * sizeof **list)))
        return gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
    for (a = job->aspect_first; a < all; a++)
        if (((a - job->aspect_first) / chunk) % parts == (size_t)job->part_index)
            (*list)[k++] = a;
    *n = k;
    return GS_OK;
}

/* ---- the sweep: workers take aspects in turn from a shared counter, and each aspect's rows go
 * to their own place, so any number of workers gives the rows of one ---- */

typedef struct rcs_shared rcs_shared;
typedef struct rcs_worker {
    rcs_shared *sh;
    gs_eval e;
    int opened;
    gs_rcs_times tm;
    gs_status st;
    gs_err err;
} rcs_worker;

struct rcs_shared {
    const gs_rcs_job *job;
    size_t nf, naspect;        /* naspect: the aspects this run evaluates, aspect[0 .. naspect-1] */
    size_t *aspect;            /* their indices, increasing */
    unsigned char *ready;      /* per evaluated aspect: done, not yet emitted */
    gs_rcs_row *rows;
    pthread_mutex_t lock;      /* guards next, done, stop, ready, emitted and the callbacks */
    size_t next, done, emitted;
    int stop;
    gs_status emit_st;         /* the emit callback's failure */
    gs_err emit_err;
};

static void *rcs_work(void *arg)
{
    rcs_worker *w = arg;
    rcs_shared *sh = w->sh;
    const gs_rcs_job *job = sh->job;
    for (;;) {
        size_t a, k, np = job->phi_deg.n;
        pthread_mutex_lock(&sh->lock);
        if (sh->stop || sh->next >= sh->naspect) {
            pthread_mutex_unlock(&sh->lock);
            break;
        }
        k = sh->next++;
        pthread_mutex_unlock(&sh->lock);
        a = sh->aspect[k];
        if (job->bistatic) {
            /* aspect a: transmitter a / nr, receiver a % nr (rx_theta-major) */
            size_t nr = job->rx_theta_deg.n * job->rx_phi_deg.n, at = a / nr, ar = a % nr;
            double th = gs_sweep_value(&job->theta_deg, at / np), ph = gs_sweep_value(&job->phi_deg, at % np), rx[2];
            gs_bi_rx_direction(job->rx_ref, th, ph, gs_sweep_value(&job->rx_theta_deg, ar / job->rx_phi_deg.n),
                               gs_sweep_value(&job->rx_phi_deg, ar % job->rx_phi_deg.n), &rx[0], &rx[1]);
            w->st = eval_one(&w->e, th, ph, rx, &job->req, sh->rows + k * sh->nf, &w->tm, &w->err);
        } else {
            w->st = eval_one(&w->e, gs_sweep_value(&job->theta_deg, a / np), gs_sweep_value(&job->phi_deg, a % np),
                             NULL, &job->req, sh->rows + k * sh->nf, &w->tm, &w->err);
        }
        pthread_mutex_lock(&sh->lock);
        if (w->st)
            sh->stop = 1;
        else {
            if (job->progress)
                job->progress(++sh->done, sh->naspect, job->progress_ud);
            /* rows leave in aspect order: this one and those after it that are done */
            sh->ready[k] = 1;
            while (job->emit && !sh->stop && sh->emitted < sh->naspect && sh->ready[sh->emitted]) {
                size_t e = sh->emitted++;
                if ((sh->emit_st = job->emit(sh->aspect[e], sh->rows + e * sh->nf, sh->nf, job->emit_ud, &sh->emit_err)))
                    sh->stop = 1;
            }
        }
        pthread_mutex_unlock(&sh->lock);
        if (w->st)
            break;
    }
    return NULL;
}

gs_status gs_rcs_run(const gs_rcs_job *job, gs_rcs_row **rows_out, size_t *nrows_out, gs_rcs_times *times,
                     gs_err *err)
{
    rcs_shared sh;
    rcs_worker *w = NULL;
    pthread_t tid[GS_MAX_THREADS];
    gs_tracer *tracer = NULL;
    double *freqs = NULL;
    gs_status st;
    gs_rcs_times tm;
    int nthr, sum_threads = 1, t, started = 0, locked = 0;

    *rows_out = NULL;
    *nrows_out = 0;
    times_init(&tm);
    memset(&sh, 0, sizeof sh);
    if ((st = job_check(job, &freqs, err)))
        goto done;
    sh.job = job;
    sh.nf = job->freq_hz.n;
    if ((st = job_aspects(job, &sh.aspect, &sh.naspect, err)))
        goto done;
    if (sh.naspect == 0) { /* nothing left for this run (a finished resume, an idle rank) */
        if (!(*rows_out = malloc(sizeof **rows_out)))
            st = gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
        goto done;
    }
    nthr = job->threads > 0 ? job->threads : 1;
    if (nthr > GS_MAX_THREADS)
        nthr = GS_MAX_THREADS;
    /* fewer aspects than threads: one worker per aspect, the rest of the threads in each aspect's
     * render and C pixel sum (bit-identical for any split) */
    if ((size_t)nthr > sh.naspect) {
        sum_threads = nthr / (int)sh.naspect;
        nthr = (int)sh.naspect;
    }
    if (job->terms.sbr.bounces > GS_SBR_MAX_BOUNCES) {
        st = gs_err_set(err, GS_ERR_ARG, "--bounces: %d is more than %d", job->terms.sbr.bounces, GS_SBR_MAX_BOUNCES);
        goto done;
    }
    /* multiple reflections: one tracer for every worker */
    if (job->terms.sbr.bounces >= 2 &&
        (st = gs_tracer_open(&tracer, job->mesh, (gs_tracer_kind)job->terms.sbr.tracer, err)))
        goto done;
    sh.rows = malloc(sh.naspect * sh.nf * sizeof *sh.rows);
    sh.ready = calloc(sh.naspect, 1);
    w = calloc((size_t)nthr, sizeof *w);
    if (!sh.rows || !sh.ready || !w) {
        st = gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
        goto done;
    }
    for (t = 0; t < nthr; t++) {
        w[t].sh = &sh;
        times_init(&w[t].tm);
        if ((st = eval_open(&w[t].e, job, freqs, tracer, sum_threads, err)))
            goto done;
        w[t].opened = 1;
        w[t].e.skip_normal = 1;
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
        gs_rcs_times_add(&tm, &w[t].tm);
    }
    if (!st && sh.emit_st) {
        st = sh.emit_st;
        gs_err_set(err, st, "%s", sh.emit_err.msg);
    }
    if (!st) {
        *rows_out = sh.rows;
        *nrows_out = sh.naspect * sh.nf;
        sh.rows = NULL;
    }
done:
    if (times)
        *times = tm;
    if (locked)
        pthread_mutex_destroy(&sh.lock);
    if (w)
        for (t = 0; t < nthr; t++)
            if (w[t].opened)
                eval_release(&w[t].e);
    free(w);
    gs_tracer_close(tracer);
    free(sh.rows);
    free(sh.ready);
    free(sh.aspect);
    free(freqs);
    return st;
}

/* ---- one aspect at a time ---- */

struct gs_eval_one {
    gs_eval e;
    gs_tracer *tracer;
    double *freqs;
};

gs_status gs_eval_open(gs_eval **out, const gs_rcs_job *job, gs_err *err)
{
    struct gs_eval_one *o;
    gs_status st;
    *out = NULL;
    if (!(o = calloc(1, sizeof *o)))
        return gs_err_set(err, GS_ERR_NOMEM, "eval: out of memory");
    if ((st = job_check(job, &o->freqs, err)))
        goto fail;
    if (job->terms.sbr.bounces >= 2 &&
        (st = gs_tracer_open(&o->tracer, job->mesh, (gs_tracer_kind)job->terms.sbr.tracer, err)))
        goto fail;
    if ((st = eval_open(&o->e, job, o->freqs, o->tracer, job->threads > 0 ? job->threads : 1, err))) {
        eval_release(&o->e);
        goto fail;
    }
    *out = &o->e; /* the first member */
    return GS_OK;
fail:
    gs_tracer_close(o->tracer);
    free(o->freqs);
    free(o);
    return st;
}

void gs_eval_close(gs_eval *e)
{
    struct gs_eval_one *o = (struct gs_eval_one *)e;
    if (!e)
        return;
    eval_release(&o->e);
    gs_tracer_close(o->tracer);
    free(o->freqs);
    free(o);
}

gs_status gs_eval_aspect(gs_eval *e, double theta_deg, double phi_deg, const gs_view_req *req, gs_rcs_row *rows,
                         gs_rcs_times *times, gs_err *err)
{
    gs_rcs_times tm;
    gs_status st;
    times_init(&tm);
    if (e->job->bistatic) {
        double rx[2];
        gs_bi_rx_direction(e->job->rx_ref, theta_deg, phi_deg, gs_sweep_value(&e->job->rx_theta_deg, 0),
                           gs_sweep_value(&e->job->rx_phi_deg, 0), &rx[0], &rx[1]);
        st = eval_one(e, theta_deg, phi_deg, rx, req ? req : &e->job->req, rows, &tm, err);
    } else {
        st = eval_one(e, theta_deg, phi_deg, NULL, req ? req : &e->job->req, rows, &tm, err);
    }
    if (times)
        *times = tm;
    return st;
}

const gs_view *gs_eval_view(const gs_eval *e) { return &e->v; }
const gs_frame *gs_eval_frame(const gs_eval *e) { return &e->fb; }
const gs_aspect *gs_eval_chain(const gs_eval *e) { return e->chain; }
