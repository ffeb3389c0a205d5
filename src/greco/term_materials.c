/*
 * Term "materials": the polarimetric surface sum (gs_po_mat, include/grecosim/greco.h).
 *
 * With a non-PEC material on some face the pixel sum, the silhouette term and the sub-pixel edge
 * polygons are summed again with the 2 x 2 weights W_pq of each pixel's, segment's and polygon's
 * material, and that S replaces the PEC one (the surface terms then add nothing to I).  The face
 * classes come from the material ID pass, which the caller renders when this term has more than
 * one class (gs_aspect_frames_wanted).  Where the silhouette term is faded the sum is taken with
 * and without the window and contour and the two are blended as the po term blends them; where
 * the sub-pixel edges are dropped at some frequency they are left out of the whole aspect.
 */
#include "term.h"

#include <stdlib.h>
#include <string.h>

typedef struct mat_state {
    gs_po_mat *pm;
    gs_rcs_row *plain;         /* nfreq rows without window and contour (a faded silhouette) */
    size_t cap;
} mat_state;

static int mat_active(const gs_aspect_opts *o, const gs_mesh *mesh) { return gs_materials_active(mesh, o->materials.mats); }

static gs_status mat_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    if (o->po.compute == GS_COMPUTE_OPENCL)
        return gs_err_set(err, GS_ERR_ARG, "--compute opencl: non-PEC materials are summed in C only (use --compute c)");
    return gs_po_mat_open(&((mat_state *)state)->pm, mesh, o->materials.mats, err);
}

int gs_term_materials_classes(const void *state, const uint16_t **face_class)
{
    return gs_po_mat_face_classes(((const mat_state *)state)->pm, face_class);
}

static gs_status mat_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    mat_state *s = state;
    if (gs_po_mat_face_classes(s->pm, NULL) > 1 && !c->in->id_class)
        return gs_err_set(err, GS_ERR_ARG, "materials: the model's faces have %d materials but no ID pass was given",
                          gs_po_mat_face_classes(s->pm, NULL));
    c->polarimetric = 1;
    return GS_OK;
}

static gs_status mat_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    mat_state *s = state;
    const gs_aspect_in *in = c->in;
    size_t f, nf = in->nfreq;
    const gs_edgefix *ef = c->ef;
    gs_status st;
    int q;
    for (f = 0; f < nf && ef; f++)
        if (!c->subpix_on[f])
            ef = NULL;
    gs_po_mat_skip_faces(s->pm, c->facet_face);
    if ((st = gs_po_mat_aspect(s->pm, in->v, in->fb, in->id_class, &c->pf, c->o->po.quad, c->rim, ef, in->freq_hz, nf,
                               c->rows, err)))
        return st;
    if (!c->sil_partial || !c->pf.has_w)
        return gs_term_facets_add_pol(c->facet_state, c, s->pm, err);
    if (nf > s->cap) {
        gs_rcs_row *p = realloc(s->plain, nf * sizeof *p);
        if (!p)
            return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
        s->plain = p;
        s->cap = nf;
    }
    memcpy(s->plain, c->rows, nf * sizeof *s->plain);
    {
        const gs_po_frame *plain;
        if ((st = gs_aspect_plain_frame(c, &plain, err)) ||
            (st = gs_po_mat_aspect(s->pm, in->v, in->fb, in->id_class, plain, c->o->po.quad, NULL, ef, in->freq_hz, nf,
                                   s->plain, err)))
            return st;
    }
    for (f = 0; f < nf; f++) {
        double w = c->sil_fade[f];
        if (w >= 1)
            continue;
        for (q = 0; q < GS_NPOL; q++)
            c->rows[f].S.s[q] = w * c->rows[f].S.s[q] + (1.0 - w) * s->plain[f].S.s[q];
    }
    return gs_term_facets_add_pol(c->facet_state, c, s->pm, err);
}

static void mat_release(void *state)
{
    mat_state *s = state;
    gs_po_mat_close(s->pm);
    free(s->plain);
}

const gs_term gs_term_materials = {"materials", GS_TERM_S, sizeof(mat_state), mat_active, mat_open, mat_prepare,
                                   mat_add,     mat_release};
