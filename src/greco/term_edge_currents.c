/*
 * Term "edge_currents": edge diffraction by equivalent edge currents (include/grecosim/mec.h), on
 * the model's edges with visibility from the z-buffer (GS_EDGES_MEC, plus the double diffraction
 * across flat faces of mec2.c unless first_order) or on edges found in the image
 * (GS_EDGES_BITMAP), added coherently to S.  GS_EDGES_MEC on a model with no edges adds nothing
 * and is not run.
 */
#include "term.h"

#include "grecosim/mec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct edge_state {
    gs_mec mec;
    gs_mec2 mec2;
    double complex *emec;      /* 3 nfreq: the term's S_VV, S_HH, S_HV per frequency */
    size_t cap;
} edge_state;

static int edge_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    return o->edge_currents.mode == GS_EDGES_BITMAP || (o->edge_currents.mode == GS_EDGES_MEC && mesh->nedges > 0);
}

static gs_status edge_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    edge_state *s = state;
    (void)mesh;
    (void)o;
    (void)err;
    gs_mec_init(&s->mec);
    gs_mec2_init(&s->mec2);
    return GS_OK;
}

static int second_order(const gs_aspect_ctx *c)
{
    return c->o->edge_currents.mode == GS_EDGES_MEC && !c->o->edge_currents.first_order;
}

static gs_status edge_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    edge_state *s = state;
    const gs_aspect_in *in = c->in;
    gs_status st;
    s->mec.mats = c->o->materials.mats; /* edges with a non-PEC face are dropped, with a warning */
    st = c->o->edge_currents.mode == GS_EDGES_MEC ? gs_mec_extract(&s->mec, c->mesh, in->v, in->fb, in->freq_max_hz, err)
                                                 : gs_mec_extract_bitmap(&s->mec, in->v, in->fb, err);
    if (!st && second_order(c))
        st = gs_mec2_extract(&s->mec2, c->mesh, c->o->materials.mats, in->v, in->fb, in->freq_max_hz, err);
    return st;
}

static gs_status edge_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    edge_state *s = state;
    size_t f, nf = c->in->nfreq;
    if (3 * nf > s->cap) {
        double complex *p = realloc(s->emec, 3 * nf * sizeof *p);
        if (!p)
            return gs_err_set(err, GS_ERR_NOMEM, "edge currents: out of memory");
        s->emec = p;
        s->cap = 3 * nf;
    }
    memset(s->emec, 0, 3 * nf * sizeof *s->emec);
    if (c->o->edge_currents.mode == GS_EDGES_BITMAP && gs_materials_active(c->mesh, c->o->materials.mats))
        s->mec.n = 0, s->mec.dropped_mat = 1; /* image edges have no face to tell: none on a non-PEC model */
    gs_mec_integral(&s->mec, c->in->freq_hz, nf, s->emec);
    if (s->mec.dropped_mat) {
        for (f = 0; f < nf; f++)
            c->rows[f].warnings |= GS_WARN_EDGE_MATERIAL;
        c->out->meas.edges_dropped = fmax(c->out->meas.edges_dropped, (double)s->mec.dropped_mat);
    }
    if (second_order(c))
        gs_mec2_integral(&s->mec2, c->in->freq_hz, nf, s->emec);
    for (f = 0; f < nf; f++) {
        c->rows[f].S.s[GS_POL_VV] += s->emec[3 * f];
        c->rows[f].S.s[GS_POL_HH] += s->emec[3 * f + 1];
        c->rows[f].S.s[GS_POL_HV] += s->emec[3 * f + 2];
        c->rows[f].S.s[GS_POL_VH] += s->emec[3 * f + 2];
    }
    return GS_OK;
}

static void edge_release(void *state)
{
    edge_state *s = state;
    gs_mec_release(&s->mec);
    gs_mec2_release(&s->mec2);
    free(s->emec);
}

const gs_term gs_term_edge_currents = {"edge_currents", GS_TERM_S, sizeof(edge_state), edge_active, edge_open,
                                       edge_prepare,    edge_add,  edge_release};
