/*
 * Term "po": the PO pixel sum over the decoded frame (include/grecosim/aspect.h).
 *
 * prepare: decodes the frame (heights, slopes, the silhouette window when the silhouette term is
 * on) and checks the pixels per wavelength used.  add: the sum I = sum D^2 e^{j 2 k h} Q w on one
 * of three back ends: the C direct sum per frequency, the C recurrence over a uniform sweep of 4
 * or more frequencies (gs_po_integral_sweep), or OpenCL (both forms, include/grecosim/po_cl.h).
 * Where the silhouette term is faded (ctx->sil_fade < 1) the window is faded with it: the sum is
 * s I_window + (1 - s) I_plain.  With materials the polarimetric sum replaces it (term_materials.c).
 */
#include "term.h"

#include "grecosim/bistatic.h"
#include "grecosim/po_cl.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>

typedef struct po_state {
    gs_cl *cl;                 /* OpenCL context (GS_COMPUTE_OPENCL), opened on first use */
    double complex *plain;     /* nfreq: the sum without the window (a faded silhouette) */
    double complex *sum;       /* nfreq: the pixel sum, added to I (the facet term added before) */
    size_t cap;
    gs_bi_frame bi;            /* a bistatic aspect's lit-and-seen pixels */
    gs_po_frame pf_rx;         /* a bistatic aspect's receiver frame, decoded */
} po_state;

/* Platform and device discovery is not safe to run in two threads at once. */
static pthread_mutex_t cl_open_lock = PTHREAD_MUTEX_INITIALIZER;

static int po_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)o;
    (void)mesh;
    return 1;
}

static gs_status po_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    const gs_aspect_in *in = c->in;
    int window = c->o->silhouette.on && c->model;
    size_t f;
    gs_status st;
    po_state *s = state;
    if ((st = gs_aspect_decode(c, &c->pf, window, err)))
        return st;
    /* bistatic: the transmitter's lit pixels that the receiver's frame sees */
    if (c->bistatic) {
        if (c->o->po.compute != GS_COMPUTE_C)
            return gs_err_set(err, GS_ERR_ARG, "bistatic: the PO sum runs in C only (--compute c)");
        if ((st = gs_po_frame_decode_mt(&s->pf_rx, in->fb_rx, in->v_rx, 0, in->threads, err)) ||
            (st = gs_bi_frame_build(&s->bi, &c->pf, in->fb, in->v, &s->pf_rx, in->fb_rx, in->v_rx, err)))
            return st;
    }
    /* a handful of pixels cannot sum the target's area and phase: ask for a finer frame */
    {
        int across = in->v->width > in->v->height ? in->v->width : in->v->height;
        if (across < GS_PO_MIN_RES) {
            c->out->want_res = GS_ASPECT_FINE_RES;
            c->out->meas.px = fmin(c->out->meas.px, (double)across);
            for (f = 0; f < in->nfreq; f++)
                c->rows[f].warnings |= GS_WARN_PO_RES;
        }
    }
    for (f = 0; f < in->nfreq; f++) {
        double ppw = GS_C0 / in->freq_hz[f] / in->v->pixel_m;
        if (ppw < GS_PO_MIN_PPW) {
            c->rows[f].warnings |= GS_WARN_PO_PPW;
            c->out->meas.ppw = fmin(c->out->meas.ppw, ppw);
        }
    }
    return GS_OK;
}

/* I over pf at every frequency of the aspect, on the options' back end. */
static gs_status po_sum(po_state *s, const gs_aspect_ctx *c, const gs_po_frame *pf, double complex *sum, gs_err *err)
{
    const gs_aspect_in *in = c->in;
    const gs_po_opts *o = &c->o->po;
    int sweep = in->uniform && !o->sweep_direct && in->nfreq >= 4;
    gs_status st;
    if (o->compute == GS_COMPUTE_OPENCL) {
        if (!s->cl) {
            pthread_mutex_lock(&cl_open_lock);
            st = gs_cl_open(&s->cl, err);
            pthread_mutex_unlock(&cl_open_lock);
            if (st)
                return st;
        }
        /* a uniform sweep: the recurrences of gs_po_integral_sweep on the device */
        if (sweep)
            return gs_po_integral_sweep_cl(s->cl, pf, o->quad, in->f0_hz, in->df_hz, in->nfreq, sum, err);
        return gs_po_integral_cl(s->cl, pf, o->quad, in->freq_hz, in->nfreq, sum, err);
    }
    /* a uniform sweep: the phase and sinc recurrences (within 1e-10 dB of the direct sum) */
    if (sweep)
        return gs_po_integral_sweep_mt(pf, o->quad, in->f0_hz, in->df_hz, in->nfreq, sum, in->threads, err);
    gs_po_integral_mt(pf, o->quad, in->freq_hz, in->nfreq, sum, in->threads);
    return GS_OK;
}

static gs_status po_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    po_state *s = state;
    size_t f, nf = c->in->nfreq;
    gs_status st;
    int any_window = 0;
    double complex *out;
    if (c->polarimetric)
        return GS_OK;
    if (c->bistatic) {
        gs_bi_integral(&s->bi, c->o->po.quad, c->in->freq_hz, nf, c->ibi, c->in->threads);
        return GS_OK;
    }
    if (nf > s->cap) {
        double complex *p = realloc(s->plain, nf * sizeof *p), *q;
        if (p)
            s->plain = p;
        q = p ? realloc(s->sum, nf * sizeof *q) : NULL;
        if (!q)
            return gs_err_set(err, GS_ERR_NOMEM, "po: out of memory");
        s->sum = q;
        s->cap = nf;
    }
    out = s->sum;
    if (!c->sil_partial || !c->pf.has_w) {
        if ((st = po_sum(s, c, &c->pf, out, err)))
            return st;
        goto done;
    }
    /* the window faded with the silhouette term */
    for (f = 0; f < nf; f++)
        any_window |= c->sil_fade[f] > 0;
    {
        const gs_po_frame *plain;
        if ((st = gs_aspect_plain_frame(c, &plain, err)) || (st = po_sum(s, c, plain, s->plain, err)))
            return st;
    }
    if (any_window && (st = po_sum(s, c, &c->pf, out, err)))
        return st;
    for (f = 0; f < nf; f++) {
        double w = c->sil_fade[f];
        if (w <= 0)
            out[f] = s->plain[f];
        else if (w < 1)
            out[f] = w * out[f] + (1.0 - w) * s->plain[f];
    }
done:
    for (f = 0; f < nf; f++)
        c->ipo[f] += out[f];
    return GS_OK;
}

static void po_release(void *state)
{
    po_state *s = state;
    if (s->cl)
        gs_cl_close(s->cl);
    free(s->plain);
    free(s->sum);
    gs_bi_frame_release(&s->bi);
    gs_po_frame_release(&s->pf_rx);
}

const gs_term gs_term_po = {"po", GS_TERM_SURFACE, sizeof(po_state), po_active, NULL, po_prepare, po_add, po_release};
