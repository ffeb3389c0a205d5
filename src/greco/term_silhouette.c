/*
 * Term "silhouette": the shadow-boundary term from the model's contour generator (gs_rim,
 * include/grecosim/greco.h), dI = -e^{j 2 k h_s} / (4 k^2 R) dl per segment.
 *
 * Regime: the form is the asymptotic integral of the band h = h_s + sqrt(2 R (x_s - x)) for
 * k R >> 1.  prepare measures k R on every visible segment and weights the term at each frequency
 * by the mean over the segments, weighted by their contributions dl/R, of the quintic smoothstep
 * from 0 at k R = GS_SIL_KR0 to 1 at GS_SIL_KR1 (ctx->sil_fade; the po term fades the silhouette
 * window with it, so that a faded term leaves the plain tangent-plane sum).  A faded aspect asks
 * for a frame of GS_ASPECT_FINE_RES pixels across (the pixel sum then resolves the boundary).
 * Measured against exact PO of a sphere: tests/test_validity.c.
 */
#include "term.h"

#include <math.h>

typedef struct sil_state {
    gs_rim rim;
} sil_state;

static int sil_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)mesh;
    return o->silhouette.on && o->po.quad == GS_QUAD_SINC;
}

static gs_status sil_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    (void)mesh;
    (void)o;
    (void)err;
    gs_rim_init(&((sil_state *)state)->rim);
    return GS_OK;
}

static gs_status sil_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    sil_state *s = state;
    const gs_rim *rim = &s->rim;
    size_t f, i;
    gs_status st;
    if ((st = gs_rim_extract(&s->rim, c->mesh, c->in->v, c->in->fb, err)))
        return st;
    c->rim = rim;
    for (f = 0; f < c->in->nfreq; f++) {
        double k = 2.0 * GS_PI * c->in->freq_hz[f] / GS_C0, num = 0, den = 0, krmin = INFINITY;
        for (i = 0; i < rim->n; i++) {
            double kap = fabs(rim->kap[i]), kr = kap > 0 ? k / kap : INFINITY, w = fabs(rim->w[i]);
            num += w * gs_smooth5((kr - GS_SIL_KR0) / (GS_SIL_KR1 - GS_SIL_KR0));
            den += w;
            if (kr < krmin)
                krmin = kr;
        }
        /* all weights 1 (or no contour): the term as it is */
        c->sil_fade[f] = krmin >= GS_SIL_KR1 || !(den > 0) ? 1.0 : num / den;
        if (c->sil_fade[f] < 1.0) {
            c->sil_partial = 1;
            c->out->meas.sil_kr = fmin(c->out->meas.sil_kr, krmin);
        }
    }
    if (c->sil_partial) {
        /* the aspect is affected as a whole: a finer frame for every frequency */
        c->out->want_res = GS_ASPECT_FINE_RES;
        for (f = 0; f < c->in->nfreq; f++)
            c->rows[f].warnings |= GS_WARN_SILHOUETTE_KR;
    }
    return GS_OK;
}

static gs_status sil_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    sil_state *s = state;
    size_t f;
    (void)err;
    if (c->polarimetric)
        return GS_OK;
    if (!c->sil_partial) {
        gs_rim_integral(&s->rim, c->in->freq_hz, c->in->nfreq, c->ipo);
        return GS_OK;
    }
    for (f = 0; f < c->in->nfreq; f++) {
        double complex t = 0;
        if (c->sil_fade[f] >= 1.0) {
            gs_rim_integral(&s->rim, &c->in->freq_hz[f], 1, &c->ipo[f]);
        } else if (c->sil_fade[f] > 0) {
            gs_rim_integral(&s->rim, &c->in->freq_hz[f], 1, &t);
            c->ipo[f] += c->sil_fade[f] * t;
        }
    }
    return GS_OK;
}

static void sil_release(void *state) { gs_rim_release(&((sil_state *)state)->rim); }

const gs_term gs_term_silhouette = {"silhouette", GS_TERM_SURFACE, sizeof(sil_state), sil_active, sil_open,
                                    sil_prepare,  sil_add,         sil_release};
