/*
 * Geometry subsystem: a front end that reads the host FIFO word by word and assembles work
 * units, and `engines` engines that each take one unit at a time.
 *
 * Units.  A state command is one unit (cycles_per_state); vertices gather into the unit that
 * completes a primitive (a triangle of TRIANGLES / TRISTRIP, the two of a QUADS quad, a line),
 * costing cycles_per_vertex (+ lights x cycles_per_light with lighting on, + [perspective]
 * cycles_per_vertex in the perspective mode) per vertex and per
 * primitive cycles_clip_test (+ cycles_clipped when the clipper actually cuts it).  The unit's
 * arithmetic is done when it is formed, in stream order, by the command processor that
 * gs_hw_execute uses too (hw/func/cmdproc.c): gs_hw_transform_light / gs_hw_transform_colour,
 * primitive assembly, gs_hw_clip_triangle and the fan, the line clipper, gs_hw_snap; its outputs
 * (snapped triangles and lines, and the state the boxes downstream need: VIEWPORT, MODE, CLEAR,
 * READBACK, FINISH) wait in the unit.
 *
 * Engines.  Unit u goes to engine u mod engines, once that engine is free; outputs leave in unit
 * order (an engine that finishes early holds its result: stalled).
 *   parallel:  an engine works its unit for its whole cost; one dispatch per cycle.
 *   pipelined: the engines are stages in series, each doing 1/engines of every unit: a unit of
 *              cost C enters every ceil(C / engines) cycles and leaves C cycles after it entered,
 *              so up to `engines` units are in flight (engine k here stands for the k-th unit in
 *              flight, busy C cycles: the sum of the stages' work).
 * Counts (per engine): busy while working, stalled while holding a finished unit, starved while
 * empty; items in = host words, out = primitives and state items.
 */
#include "sim_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the functional part of a unit: the command processor (hw/func/cmdproc.c) ---- */

static void out_state(geo_unit *u, uint32_t cmd)
{
    geo_item *it = &u->out[u->nout++];
    it->kind = IT_STATE;
    it->cmd = cmd;
}

/* The processor's outputs, into the unit being formed (ctx). */
static void emit_tri(void *ctx, const gs_hw_wvert v[3])
{
    geo_unit *u = ctx;
    geo_item *it = &u->out[u->nout++];
    it->kind = IT_TRI;
    it->cmd = 0;
    it->v[0] = v[0];
    it->v[1] = v[1];
    it->v[2] = v[2];
}

static void emit_line(void *ctx, const gs_hw_wvert v[2])
{
    geo_unit *u = ctx;
    geo_item *it = &u->out[u->nout++];
    it->kind = IT_LINE;
    it->cmd = 0;
    it->v[0] = v[0];
    it->v[1] = v[1];
}

/* Apply command idx (all its words read) to the unit being formed; returns 1 if the unit is
 * complete.  The stream was validated by the prepass.  Costs: a state command cycles_per_state;
 * a vertex cycles_per_vertex (+ lights x cycles_per_light with lighting on), and each primitive
 * it completes cycles_clip_test (+ cycles_clipped when the clipper cut it and kept some). */
static int receive(sim *s, geo_box *g, size_t idx)
{
    const gs_machine *m = s->m;
    const gs_cmd *c = &s->b->cmd[idx];
    gs_cmdproc *p = &g->proc;
    if (c->op == GS_CMD_VERTEX) {
        const uint64_t tests0 = p->tris_in + p->lines, clipped0 = p->clipped;
        int drew;
        g->unit.cost += (uint64_t)m->geometry.cycles_per_vertex;
        if (p->mode & GS_MODE_LIGHTING)
            g->unit.cost += (uint64_t)p->lights * (uint64_t)m->geometry.cycles_per_light;
        if (p->mode & GS_MODE_PERSPECTIVE)
            g->unit.cost += (uint64_t)m->perspective.cycles_per_vertex;
        drew = gs_cmdproc_apply(p, c);
        g->unit.cost += (p->tris_in + p->lines - tests0) * (uint64_t)m->geometry.cycles_clip_test +
                        (p->clipped - clipped0) * (uint64_t)m->geometry.cycles_clipped;
        return drew;
    }
    g->unit.cost += (uint64_t)m->geometry.cycles_per_state;
    gs_cmdproc_apply(p, c);
    switch (c->op) {
    case GS_CMD_VIEWPORT:
    case GS_CMD_MODE:
    case GS_CMD_CLEAR:
    case GS_CMD_READBACK:
        out_state(&g->unit, (uint32_t)idx);
        break;
    case GS_CMD_FINISH:
        g->end_sent = 1;
        out_state(&g->unit, (uint32_t)idx);
        break;
    default: /* XFORM, NXFORM, BEGIN, END: registers only */
        break;
    }
    return 1;
}

gs_status sim_geo_init(sim *s)
{
    static const gs_cmdproc_emit emit = {emit_tri, emit_line};
    geo_box *g = &s->geo;
    g->ci = 0;
    g->have = 0;
    g->cw = s->ncmd ? gs_cmd_words(&s->b->cmd[0]) : 0;
    g->front_next = 0;
    gs_cmdproc_init(&g->proc, s->m, &emit, &g->unit);
    return GS_OK;
}

/* The unit just formed is the last: every engine that is or becomes empty is idle, not starved. */
static void geo_end_formed(sim *s, uint64_t t)
{
    sim_stage *stg = &s->stage[ST_GEOMETRY];
    int k;
    for (k = 0; k < stg->nunits; k++) {
        stg->unit[k].done = 1;
        if (s->geo.slot[k].state == 0)
            unit_set(s, &stg->unit[k], ACT_IDLE, t);
    }
}

void sim_geo_tick(sim *s, uint64_t t)
{
    const gs_machine *m = s->m;
    geo_box *g = &s->geo;
    sim_stage *stg = &s->stage[ST_GEOMETRY];
    sim_fifo *in = &s->host_fifo, *out = &s->geo_fifo;
    const int n = m->geometry.engines;
    uint64_t nx = SIM_NEVER;
    int k;

    /* engines finishing their units */
    for (k = 0; k < n; k++) {
        geo_slot *sl = &g->slot[k];
        if (sl->state == 1 && sl->done_at <= t) {
            sl->state = 2;
            unit_set(s, &stg->unit[k], ACT_STALLED, sl->done_at);
            stg->unit[k].waits = out->name;
        }
    }
    /* emission in unit order */
    while (g->emit < g->disp) {
        int e = (int)(g->emit % (uint64_t)n);
        geo_slot *sl = &g->slot[e];
        sim_unit *u = &stg->unit[e];
        if (sl->state != 2)
            break;
        while (sl->emitted < sl->u.nout && fifo_room(out)) {
            fifo_push(s, out, &sl->u.out[sl->emitted], t);
            sl->emitted++;
            stg->items_out++;
        }
        if (sl->emitted < sl->u.nout) {
            out->prod_waiting = 1;
            break;
        }
        sl->state = 0;
        g->emit++;
        unit_wait_input(s, u, t, in->name);
    }

    /* front end: read words, form units, dispatch */
    for (;;) {
        if (!g->pending) {
            if (g->end_sent)
                break;
            if (g->ci >= s->ncmd) { /* the stream ends without FINISH */
                memset(&g->unit, 0, sizeof g->unit);
                g->unit.cost = (uint64_t)m->geometry.cycles_per_state;
                out_state(&g->unit, SIM_CMD_END);
                g->end_sent = 1;
                g->pending = 1;
                geo_end_formed(s, t);
            } else {
                uint64_t ready = SIM_NEVER;
                while (g->have < g->cw) {
                    if (!fifo_peek(in, 0, t, &ready))
                        break;
                    fifo_pop(s, in, 0, t);
                    g->have++;
                }
                if (g->have < g->cw) {
                    fifo_wait(s, in, 0, ready, &stg->unit[0]);
                    g->front_next = ready;
                    break;
                }
                if (receive(s, g, g->ci)) {
                    g->pending = 1;
                    if (g->end_sent)
                        geo_end_formed(s, t);
                }
                g->ci++;
                g->have = 0;
                g->cw = g->ci < s->ncmd ? gs_cmd_words(&s->b->cmd[g->ci]) : 0;
                continue;
            }
        }
        /* dispatch the pending unit */
        {
            int d = (int)(g->disp % (uint64_t)n);
            geo_slot *sl = &g->slot[d];
            uint64_t cost;
            if (sl->state != 0)
                break;
            if (t < g->issue_ready) {
                if (g->issue_ready < nx)
                    nx = g->issue_ready;
                break;
            }
            cost = g->unit.cost ? g->unit.cost : 1;
            sl->u = g->unit;
            sl->state = 1;
            sl->emitted = 0;
            sl->done_at = t + cost;
            unit_set(s, &stg->unit[d], ACT_BUSY, t);
            if (m->geometry.mode == GS_GEO_PIPELINED) {
                uint64_t ii = (cost + (uint64_t)n - 1) / (uint64_t)n;
                g->issue_ready = t + (ii ? ii : 1);
            } else {
                g->issue_ready = t + 1;
            }
            g->disp++;
            g->pending = 0;
            g->unit.cost = 0;
            g->unit.nout = 0;
        }
    }

    for (k = 0; k < n; k++)
        if (g->slot[k].state == 1 && g->slot[k].done_at < nx)
            nx = g->slot[k].done_at;
    if (!g->pending && !g->end_sent && g->have < g->cw && g->front_next < nx)
        nx = g->front_next;
    stg->next = nx;
    stg->unit[0].next = nx;
    if (g->end_sent && !g->pending && g->emit == g->disp) {
        /* everything left: the geometry is done */
        for (k = 0; k < n; k++)
            unit_set(s, &stg->unit[k], ACT_IDLE, t);
    }
}
