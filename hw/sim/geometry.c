/*
 * Geometry subsystem: a front end that reads the host FIFO word by word and assembles work
 * units, and `engines` engines that each take one unit at a time.
 *
 * Units.  A state command is one unit (cycles_per_state); vertices gather into the unit that
 * completes a primitive (a triangle of TRIANGLES / TRISTRIP, the two of a QUADS quad, a line),
 * costing cycles_per_vertex (+ lights x cycles_per_light with lighting on) per vertex and per
 * primitive cycles_clip_test (+ cycles_clipped when the clipper actually cuts it).  The unit's
 * arithmetic is done when it is formed, in stream order, with hw/func/exec.c's units and order:
 * gs_hw_transform_light / gs_hw_transform_colour, primitive assembly, gs_hw_clip_triangle and the
 * fan, the line clipper, gs_hw_snap; its outputs (snapped triangles and lines, and the state the
 * boxes downstream need: VIEWPORT, MODE, CLEAR, READBACK, FINISH) wait in the unit.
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

/* ---- the functional part of a unit ---- */

static void out_state(geo_unit *u, uint32_t cmd)
{
    geo_item *it = &u->out[u->nout++];
    it->kind = IT_STATE;
    it->cmd = cmd;
}

static void draw_triangle(sim *s, geo_box *g, const gs_hw_cvert *a, const gs_hw_cvert *b, const gs_hw_cvert *d)
{
    const gs_machine *m = s->m;
    gs_hw_cvert tri[3], poly[9];
    gs_hw_wvert w[9];
    int np, i;
    tri[0] = *a;
    tri[1] = *b;
    tri[2] = *d;
    s->tris_in++;
    g->unit.cost += (uint64_t)m->geometry.cycles_clip_test;
    np = gs_hw_clip_triangle(&g->st, tri, poly);
    if (np < 3)
        return;
    if (np != 3 || memcmp(poly, tri, sizeof tri) != 0)
        g->unit.cost += (uint64_t)m->geometry.cycles_clipped;
    for (i = 0; i < np; i++)
        gs_hw_snap(m, &poly[i], &w[i]);
    for (i = 1; i + 1 < np; i++) {
        geo_item *it = &g->unit.out[g->unit.nout++];
        it->kind = IT_TRI;
        it->cmd = 0;
        it->v[0] = w[0];
        it->v[1] = w[i];
        it->v[2] = w[i + 1];
    }
}

static void draw_line(sim *s, geo_box *g, const gs_hw_cvert *a, const gs_hw_cvert *b)
{
    const gs_machine *m = s->m;
    gs_hw_cvert seg[2], orig[2];
    geo_item *it;
    seg[0] = orig[0] = *a;
    seg[1] = orig[1] = *b;
    s->lines++;
    g->unit.cost += (uint64_t)m->geometry.cycles_clip_test;
    if (!gs_hw_clip_line(seg))
        return;
    if (memcmp(seg, orig, sizeof seg) != 0)
        g->unit.cost += (uint64_t)m->geometry.cycles_clipped;
    it = &g->unit.out[g->unit.nout++];
    it->kind = IT_LINE;
    it->cmd = 0;
    gs_hw_snap(m, &seg[0], &it->v[0]);
    gs_hw_snap(m, &seg[1], &it->v[1]);
}

/* A vertex: transform, cost, primitive assembly (exec.c's vertex()).  Returns 1 if it completed
 * a primitive (the unit is formed). */
static int vertex(sim *s, geo_box *g, const gs_cmd *cmd)
{
    const gs_machine *m = s->m;
    gs_hw_cvert v;
    uint64_t i;
    int drew = 0;
    if (g->mode & GS_MODE_LIGHTING) {
        gs_hw_transform_light(&g->st, &cmd->f[0], &cmd->f[3], &v);
        g->unit.cost +=
            (uint64_t)m->geometry.cycles_per_vertex + (uint64_t)g->lights * (uint64_t)m->geometry.cycles_per_light;
    } else {
        gs_hw_transform_colour(&g->st, &cmd->f[0], &cmd->f[3], &v);
        g->unit.cost += (uint64_t)m->geometry.cycles_per_vertex;
    }
    s->vertices++;
    i = g->nvert++;
    switch (g->prim) {
    case GS_PRIM_TRIANGLES:
        g->pend[g->npend++] = v;
        if (g->npend == 3) {
            draw_triangle(s, g, &g->pend[0], &g->pend[1], &g->pend[2]);
            g->npend = 0;
            drew = 1;
        }
        break;
    case GS_PRIM_QUADS:
        g->pend[g->npend++] = v;
        if (g->npend == 4) {
            draw_triangle(s, g, &g->pend[0], &g->pend[1], &g->pend[2]);
            draw_triangle(s, g, &g->pend[0], &g->pend[2], &g->pend[3]);
            g->npend = 0;
            drew = 1;
        }
        break;
    case GS_PRIM_TRISTRIP:
        if (i >= 2) {
            if (((i - 2) & 1) == 0)
                draw_triangle(s, g, &g->pend[0], &g->pend[1], &v);
            else
                draw_triangle(s, g, &g->pend[1], &g->pend[0], &v);
            drew = 1;
        }
        if (i >= 1) {
            g->pend[0] = g->pend[1];
            g->pend[1] = v;
        } else {
            g->pend[1] = v;
        }
        break;
    case GS_PRIM_LINES:
        g->pend[g->npend++] = v;
        if (g->npend == 2) {
            draw_line(s, g, &g->pend[0], &g->pend[1]);
            g->npend = 0;
            drew = 1;
        }
        break;
    default: /* GS_PRIM_LINESTRIP */
        if (i >= 1) {
            draw_line(s, g, &g->pend[0], &v);
            drew = 1;
        }
        g->pend[0] = v;
        break;
    }
    return drew;
}

/* Apply command idx (all its words read) to the unit being formed; returns 1 if the unit is
 * complete.  The stream was validated by the prepass. */
static int receive(sim *s, geo_box *g, size_t idx)
{
    const gs_cmd *c = &s->b->cmd[idx];
    int r, k;
    if (c->op == GS_CMD_VERTEX)
        return vertex(s, g, c);
    g->unit.cost += (uint64_t)s->m->geometry.cycles_per_state;
    switch (c->op) {
    case GS_CMD_XFORM:
        for (r = 0; r < 3; r++)
            for (k = 0; k < 4; k++)
                g->st.xform[r][k] = c->f[4 * r + k];
        break;
    case GS_CMD_NXFORM:
        for (r = 0; r < 3; r++)
            for (k = 0; k < 3; k++)
                g->st.nxform[r][k] = c->f[3 * r + k];
        break;
    case GS_CMD_VIEWPORT:
        g->st.width = c->i[0];
        g->st.height = c->i[1];
        for (k = 0; k < 3; k++) {
            g->st.vp_scale[k] = c->f[k];
            g->st.vp_off[k] = c->f[3 + k];
        }
        out_state(&g->unit, (uint32_t)idx);
        break;
    case GS_CMD_MODE:
        g->mode = (unsigned)c->i[0];
        g->lights = c->i[1];
        g->st.two_sided = (g->mode & GS_MODE_TWO_SIDED) != 0;
        out_state(&g->unit, (uint32_t)idx);
        break;
    case GS_CMD_BEGIN:
        g->in_prim = 1;
        g->prim = c->i[0];
        g->nvert = 0;
        g->npend = 0;
        break;
    case GS_CMD_END:
        g->in_prim = 0;
        g->npend = 0;
        break;
    case GS_CMD_FINISH:
        g->end_sent = 1;
        out_state(&g->unit, (uint32_t)idx);
        break;
    default: /* CLEAR, READBACK */
        out_state(&g->unit, (uint32_t)idx);
        break;
    }
    return 1;
}

gs_status sim_geo_init(sim *s)
{
    geo_box *g = &s->geo;
    g->ci = 0;
    g->have = 0;
    g->cw = s->ncmd ? gs_cmd_words(&s->b->cmd[0]) : 0;
    g->front_next = 0;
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
