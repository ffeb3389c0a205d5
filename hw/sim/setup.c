/*
 * Polygon setup: edge functions and plane equations of each snapped triangle (gs_hw_setup, with
 * the viewport and two-sidedness of the VIEWPORT and MODE items that reached it), line setup
 * (gs_hw_line_setup).  A kept primitive goes to the pool of set-up primitives and its slot to the
 * edge processor; a rejected one (degenerate, off the viewport) costs its setup time and goes no
 * further.  Costs: cycles_per_triangle ([colourindex] setup_cycles_per_triangle in colour-index
 * mode), cycles_per_line, 1 per state item.  Items in = triangles,
 * lines and state items; out = those kept.
 */
#include "sim_internal.h"

/* Work one item popped at cycle t; returns its cost and sets the output. */
static uint64_t setup_item(sim *s, setup_box *b, const geo_item *it)
{
    const gs_machine *m = s->m;
    uint32_t k;
    b->have_out = 0;
    switch (it->kind) {
    case IT_TRI:
        k = pool_get(s);
        if (k == UINT32_MAX) {
            s->st = gs_err_set(s->err, GS_ERR_INTERNAL, "simulation: set-up primitive pool exhausted");
            return 1;
        }
        if (gs_hw_setup(m, &b->st, it->v, &s->pool[k].u.tri)) {
            s->tris_setup++;
            b->out.kind = IT_TRI;
            b->out.ref = k;
            b->have_out = 1;
        } else {
            pool_unref(s, k, 1);
        }
        return (uint64_t)(b->st.colour_index ? m->colourindex.setup_cycles_per_triangle : m->setup.cycles_per_triangle);
    case IT_LINE:
        k = pool_get(s);
        if (k == UINT32_MAX) {
            s->st = gs_err_set(s->err, GS_ERR_INTERNAL, "simulation: set-up primitive pool exhausted");
            return 1;
        }
        if (gs_hw_line_setup(m, &b->st, it->v, &s->pool[k].u.line)) {
            s->fragments += (uint64_t)s->pool[k].u.line.n;
            b->out.kind = IT_LINE;
            b->out.ref = k;
            b->have_out = 1;
        } else {
            pool_unref(s, k, 1);
        }
        return (uint64_t)m->setup.cycles_per_line;
    default: /* IT_STATE */
        if (it->cmd != SIM_CMD_END) {
            const gs_cmd *c = &s->b->cmd[it->cmd];
            if (c->op == GS_CMD_VIEWPORT) {
                b->st.width = c->i[0];
                b->st.height = c->i[1];
            } else if (c->op == GS_CMD_MODE) {
                b->st.two_sided = ((unsigned)c->i[0] & GS_MODE_TWO_SIDED) != 0;
                b->st.colour_index = ((unsigned)c->i[0] & GS_MODE_COLOUR_INDEX) != 0;
            }
        }
        b->out.kind = IT_STATE;
        b->out.ref = it->cmd;
        b->have_out = 1;
        return 1;
    }
}

static int is_end(const sim *s, const ref_item *r)
{
    return r->kind == IT_STATE && (r->ref == SIM_CMD_END || s->b->cmd[r->ref].op == GS_CMD_FINISH);
}

void sim_setup_tick(sim *s, uint64_t t)
{
    setup_box *b = &s->setup;
    sim_unit *u = sim_u(s, ST_SETUP, 0);
    sim_stage *g = &s->stage[ST_SETUP];
    sim_fifo *in = &s->geo_fifo, *out = &s->setup_fifo;

    g->next = u->next = SIM_NEVER;
    for (;;) {
        if (b->state == 1) {
            if (t < b->busy_until) {
                g->next = u->next = b->busy_until;
                return;
            }
            b->state = 2;
        }
        if (b->state == 2) {
            if (b->have_out) {
                if (!fifo_room(out)) {
                    unit_set(s, u, ACT_STALLED, b->busy_until);
                    u->waits = out->name;
                    out->prod_waiting = 1;
                    return;
                }
                fifo_push(s, out, &b->out, t);
                g->items_out++;
                b->have_out = 0;
                if (is_end(s, &b->out)) {
                    u->done = 1;
                    unit_set(s, u, ACT_IDLE, t);
                    b->state = 3;
                    return;
                }
            }
            b->state = 0;
        }
        if (b->state == 3)
            return;
        {
            uint64_t ready = SIM_NEVER;
            const geo_item *it = fifo_peek(in, 0, t, &ready);
            uint64_t cost;
            if (!it) {
                unit_wait_input(s, u, t, in->name);
                fifo_wait(s, in, 0, ready, u);
                g->next = u->next;
                return;
            }
            unit_set(s, u, ACT_BUSY, t);
            cost = setup_item(s, b, it);
            fifo_pop(s, in, 0, t);
            b->busy_until = t + (cost ? cost : 1);
            b->state = 1;
        }
    }
}
