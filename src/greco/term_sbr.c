/*
 * Term "sbr": multiple reflections, bounces 2..N, by rays launched from the frame's covered
 * pixels (include/grecosim/sbr.h), added to S.  The tracer is shared by every evaluator of a job
 * (gs_aspect_open's tracer); the rays are this evaluator's.
 */
#include "term.h"

#include "grecosim/sbr.h"

typedef struct sbr_state {
    gs_sbr sbr;
} sbr_state;

static int sbr_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)mesh;
    return o->sbr.bounces >= 2;
}

static gs_status sbr_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    (void)mesh;
    (void)o;
    (void)err;
    gs_sbr_init(&((sbr_state *)state)->sbr);
    return GS_OK;
}

static gs_status sbr_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    const gs_sbr_opts *o = &c->o->sbr;
    return gs_sbr_trace(&((sbr_state *)state)->sbr, c->tracer, c->mesh, c->o->materials.mats, c->in->fb, c->in->v,
                        o->bounces, GS_C0 / c->in->freq_max_hz, o->rays_per_wavelength, err);
}

static gs_status sbr_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    const gs_sbr *s = &((sbr_state *)state)->sbr;
    const gs_aspect_in *in = c->in;
    size_t f;
    /* a uniform sweep: the phase and footprint recurrences */
    if (in->uniform && !c->o->po.sweep_direct && in->nfreq >= 4)
        return gs_sbr_add_sweep(s, in->f0_hz, in->df_hz, in->nfreq, c->rows, err);
    for (f = 0; f < in->nfreq; f++)
        gs_sbr_add(s, in->freq_hz[f], &c->rows[f].S);
    return GS_OK;
}

static void sbr_release(void *state) { gs_sbr_release(&((sbr_state *)state)->sbr); }

const gs_term gs_term_sbr = {"sbr", GS_TERM_S, sizeof(sbr_state), sbr_active, sbr_open, sbr_prepare, sbr_add,
                             sbr_release};
