/*
 * Term "go_check": geometrical optics, sum of pi |R1 R2| over the frame's specular points
 * (include/grecosim/curvature.h), written beside S in the rows (go_m2, go_kind); S is untouched.
 */
#include "term.h"

#include "grecosim/curvature.h"

typedef struct go_state {
    gs_go_est go;
} go_state;

static int go_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)mesh;
    return o->go_check.on;
}

static gs_status go_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    return gs_go_estimate(c->in->fb, c->in->v, &((go_state *)state)->go, err);
}

static gs_status go_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    const gs_go_est *go = &((go_state *)state)->go;
    size_t f;
    (void)err;
    for (f = 0; f < c->in->nfreq; f++) {
        c->rows[f].go_m2 = go->go_m2;
        c->rows[f].go_kind = (int)go->kind;
    }
    return GS_OK;
}

const gs_term gs_term_go_check = {"go_check", GS_TERM_S, sizeof(go_state), go_active, NULL, go_prepare, go_add, NULL};
