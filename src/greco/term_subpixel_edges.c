/*
 * Term "subpixel_edges": the model's edges placed to sub-pixel accuracy (gs_edgefix,
 * include/grecosim/greco.h): the strips between each edge and the pixel grid integrated exactly.
 *
 * Regime: the corrections are placed within pixels and integrated on the face's plane; the pixel
 * sum they correct holds only while a pixel is small against the wavelength.  Below
 * GS_SUBPIX_MIN_PPW pixels per wavelength (at a frequency) the term is dropped there.
 */
#include "term.h"
#include "edgefix_int.h"

#include "grecosim/bistatic.h"

#include <math.h>

typedef struct subpix_state {
    gs_edgefix ef;
    gs_edgefix ef_rx;          /* a bistatic aspect's: the receiver's frame's polygons */
} subpix_state;

static int subpix_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)mesh;
    return o->subpixel_edges.on && o->po.quad == GS_QUAD_SINC;
}

static gs_status subpix_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    (void)mesh;
    (void)o;
    (void)err;
    gs_edgefix_init(&((subpix_state *)state)->ef);
    gs_edgefix_init(&((subpix_state *)state)->ef_rx);
    return GS_OK;
}

static gs_status subpix_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    subpix_state *s = state;
    size_t f;
    gs_status st;
    if ((st = gs_edgefix_extract(&s->ef, c->mesh, c->in->v, c->in->fb, err)))
        return st;
    if (c->facet_face)
        gs_edgefix_drop_faces(&s->ef, c->facet_face); /* exact there already */
    /* bistatic: the receiver's frame's polygons too (include/grecosim/bistatic.h; no facet term) */
    if (c->bistatic && (st = gs_edgefix_extract(&s->ef_rx, c->mesh, c->in->v_rx, c->in->fb_rx, err)))
        return st;
    c->ef = &s->ef;
    for (f = 0; f < c->in->nfreq; f++) {
        double ppw = GS_C0 / c->in->freq_hz[f] / c->in->v->pixel_m;
        c->subpix_on[f] = ppw >= GS_SUBPIX_MIN_PPW;
        if (!c->subpix_on[f] && s->ef.n > 0) {
            c->rows[f].warnings |= GS_WARN_SUBPIX_PPW;
            c->out->meas.ppw = fmin(c->out->meas.ppw, ppw);
        }
    }
    return GS_OK;
}

static gs_status subpix_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    subpix_state *s = state;
    size_t f, nf = c->in->nfreq;
    int all = 1;
    (void)err;
    if (c->polarimetric)
        return GS_OK;
    if (c->bistatic) {
        const gs_aspect_in *in = c->in;
        gs_bi_edges_add(&s->ef, 1, in->fb, in->v, in->fb_rx, in->v_rx, in->v, in->v_rx, in->freq_hz, c->subpix_on, nf,
                        c->ibi);
        gs_bi_edges_add(&s->ef_rx, 0, in->fb_rx, in->v_rx, in->fb, in->v, in->v, in->v_rx, in->freq_hz, c->subpix_on,
                        nf, c->ibi);
        return GS_OK;
    }
    for (f = 0; f < nf; f++)
        all &= c->subpix_on[f];
    if (all) {
        gs_edgefix_integral(&s->ef, c->in->freq_hz, nf, c->ipo);
        return GS_OK;
    }
    for (f = 0; f < nf; f++)
        if (c->subpix_on[f])
            gs_edgefix_integral(&s->ef, &c->in->freq_hz[f], 1, &c->ipo[f]);
    return GS_OK;
}

static void subpix_release(void *state)
{
    gs_edgefix_release(&((subpix_state *)state)->ef);
    gs_edgefix_release(&((subpix_state *)state)->ef_rx);
}

const gs_term gs_term_subpixel_edges = {"subpixel_edges", GS_TERM_SURFACE, sizeof(subpix_state), subpix_active,
                                        subpix_open,      subpix_prepare,  subpix_add,           subpix_release};
